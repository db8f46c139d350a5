//! What every command judges with: the suite's cases, the stacks' expectations, which oracle
//! models judge a stack, and the verdict of one case.

pub mod attribution;
pub mod expectations;
pub mod judge;
pub mod prediction_cache;
pub mod signature;
pub mod stack_defs;
pub mod stacks;
pub mod suite;
