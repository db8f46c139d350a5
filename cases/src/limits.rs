//! Size bounds on scenes, enforced while a file is parsed so that an oversized scene is refused
//! with the position of the offending field instead of being allocated.

use serde::de::{Deserialize, Deserializer, Error};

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

/// A list of at most `N` elements.
pub fn bounded<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    let v = Vec::<T>::deserialize(d)?;
    if v.len() > N {
        return Err(D::Error::custom(format!(
            "{} elements where at most {N} are allowed",
            v.len()
        )));
    }
    Ok(v)
}
