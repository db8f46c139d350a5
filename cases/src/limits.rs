//! Size bounds on scenes, enforced while a file is parsed so that an oversized scene is refused
//! with the position of the offending field instead of being allocated.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{Deserialize, DeserializeSeed, Deserializer, Error, SeqAccess, Visitor};

/// Largest width or height of any framebuffer, texture or renderbuffer.
pub const MAX_DIMENSION: u32 = 4096;
/// Most commands in a scene.
pub const MAX_COMMANDS: usize = 4096;
/// Most vertices in one draw (a multiple of 3).
pub const MAX_VERTICES_PER_DRAW: usize = 3 * 65536;
/// Most textures, renderbuffers or framebuffer objects in a scene.
pub const MAX_OBJECTS: usize = 64;
/// Colour attachments per framebuffer and draw buffers (GL_MAX_DRAW_BUFFERS on every stack).
pub const MAX_DRAW_BUFFERS: usize = 8;

/// A width or height in `1..=MAX_DIMENSION`.
pub fn dimension<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    let v = u32::deserialize(d)?;
    if v == 0 || v > MAX_DIMENSION {
        return Err(D::Error::custom(format!(
            "dimension {v} is outside 1..={MAX_DIMENSION}"
        )));
    }
    Ok(v)
}

/// A list of at most `N` elements, refused at the first element beyond them (before the rest
/// of the list is read or allocated).
pub fn bounded<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    d.deserialize_seq(Bounded::<T, N>(PhantomData))
}

struct Bounded<T, const N: usize>(PhantomData<T>);

impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for Bounded<T, N> {
    type Value = Vec<T>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "a list of at most {N} elements")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
        let mut v = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(N));
        while v.len() < N {
            match seq.next_element()? {
                Some(x) => v.push(x),
                None => return Ok(v),
            }
        }
        match seq.next_element_seed(Excess::<N>)? {
            Some(never) => match never {},
            None => Ok(v),
        }
    }
}

/// The element after the `N`th: refused before it is read, so the error points at it.
struct Excess<const N: usize>;

impl<'de, const N: usize> DeserializeSeed<'de> for Excess<N> {
    type Value = std::convert::Infallible;

    fn deserialize<D: Deserializer<'de>>(self, _: D) -> Result<Self::Value, D::Error> {
        Err(D::Error::custom(format!(
            "a list of at most {N} elements; this is element {}",
            N + 1
        )))
    }
}
