//! What the sweeps iterate over: every driver profile and every colour format.

use umbra_cases::ir::Format;
use umbra_oracle::Driver;

/// Every driver the oracle has a profile of.
pub const DRIVERS: [Driver; 4] = [
    Driver::Llvmpipe,
    Driver::Softpipe,
    Driver::Zink,
    Driver::Lavapipe,
];

/// Every colour format, in the order the sweeps visit them (a seeded sweep depends on it).
pub const COLOR_FORMATS: [Format; 7] = [
    Format::Rgba8,
    Format::R8,
    Format::Rgba8Snorm,
    Format::Rgba16f,
    Format::Rgba32f,
    Format::Rgb32f,
    Format::R32f,
];
