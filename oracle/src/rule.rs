//! The rules that make a spec-mode expectation wider than one value. Every widening names one.

use serde::{Deserialize, Serialize};

/// A rule of GL 4.6 or Vulkan 1.3 that leaves a result open.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Rule {
    /// GL 4.6 §14.6.1 / Vulkan §28.7: which triangle owns a pixel centre exactly on an edge is
    /// not fixed (only that a shared edge is covered once), and SUBPIXEL_BITS may be as low as 4.
    FillRuleTie,
    /// GL 4.6 §2.3.4.1: floating-point operations are accurate to about 1 part in 10^5
    /// (interpolated attributes and depth).
    FloatPrecision,
    /// Vulkan 1.3, Fundamentals, "Floating-Point Format Conversions": a value between two representable
    /// values converts to either; GL 4.6 §2.3.4.2 only defines the binary16 encoding and fixes
    /// no rounding, so GL is held to the same rule. GLSL 4.60 §4.7.1: a denormalized value input
    /// to or produced in a shader may be flushed to zero.
    FloatConversion,
    /// GL 4.6 §2.3.5.2: float to normalized fixed point may round to either neighbour.
    NormalizedConversion,
    /// GL 4.6 §17.3.6: blending precision need only be that of the destination.
    BlendPrecision,
    /// GL 4.6 §2.3.5.2 / §17.3.4: depth converted to D16/D24 is one of the two closest values.
    DepthConversion,
    /// GL 4.6 Appendix A: only invariant geometry is guaranteed the same depth; a depth test
    /// against other, coplanar geometry may go either way.
    DepthNotInvariant,
    /// GL 4.6 §18.3.1: a LINEAR blit may or may not clamp reads to the source rectangle.
    BlitLinearClamp,
    /// GL 4.6 §18.3.1 / §2.3.4.1: a scaled NEAREST blit whose source coordinate is on a texel
    /// boundary or within floating-point accuracy (1 part in 10^5) of one reads either texel.
    BlitNearestTie,
    /// GL 4.6 §18.3.1: a blit reads as glReadPixels does; values from outside the read
    /// framebuffer are undefined (§18.2).
    BlitSourceOutside,
    /// GL 4.6 §8.14.2 / Vulkan §16.8: LINEAR weights carry an implementation-chosen number of
    /// sub-texel bits; NEAREST at a texel boundary may pick either texel.
    TexelSelection,
    /// GL 4.6 §8.14.4: glGenerateMipmap requires no particular filter.
    MipmapFilter,
    /// GL 4.6 §9.3.1: sampling an image attached to the draw framebuffer is undefined.
    FeedbackLoop,
    /// GL 4.6 §17.4.1 / §9.4.4: a command on an incomplete framebuffer has no defined result.
    IncompleteFramebuffer,
    /// Too many alternatives for one texel: merged into their hull.
    MergedAlternatives,
    /// GL 4.6 §8.5 / §9.2.4: new texture and renderbuffer storage (and a new pbuffer) has
    /// undefined contents until written.
    UndefinedContents,
    /// The oracle does not model this case (it names what) and predicts nothing for it.
    Unmodelled,
    /// GL 4.6 §13.7 / Vulkan 1.3 "Primitive Clipping": clipping makes new vertices, snapped to
    /// the sub-pixel grid like any other (or none in x and y under a guard band), so coverage
    /// near a clipped edge and the clipped polygon's depth depend on where they land.
    ClippedVertex,
    /// GL 4.6 §18.3.1: a blit within one buffer whose source and destination rectangles
    /// overlap has an undefined result.
    BlitOverlap,
}

impl Rule {
    /// The rule in words, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            Rule::FillRuleTie => "GL 4.6 §14.6.1: pixel centre on an edge; either triangle may own it (SUBPIXEL_BITS >= 4)",
            Rule::FloatPrecision => "GL 4.6 §2.3.4.1: floating-point results accurate to about 1 part in 10^5",
            Rule::FloatConversion => "Vulkan 1.3 Floating-Point Format Conversions: float conversion may round to either neighbour; GLSL 4.60 §4.7.1: denormals may flush to zero",
            Rule::NormalizedConversion => "GL 4.6 §2.3.5.2: float to normalized fixed point may round either way",
            Rule::BlendPrecision => "GL 4.6 §17.3.6: blending need only have the destination's precision",
            Rule::DepthConversion => "GL 4.6 §2.3.5.2: fixed-point depth is one of the two closest values",
            Rule::DepthNotInvariant => "GL 4.6 Appendix A: depth of different (non-invariant) geometry is not guaranteed equal",
            Rule::BlitLinearClamp => "GL 4.6 §18.3.1: LINEAR blits may or may not clamp to the source rectangle",
            Rule::BlitNearestTie => "GL 4.6 §18.3.1/§2.3.4.1: NEAREST blit source coordinate on a texel boundary or within float accuracy of one",
            Rule::BlitSourceOutside => "GL 4.6 §18.3.1/§18.2: blit source outside the read framebuffer, undefined",
            Rule::TexelSelection => "GL 4.6 §8.14.2: texel selection and LINEAR weights have implementation precision",
            Rule::MipmapFilter => "GL 4.6 §8.14.4: glGenerateMipmap requires no particular filter",
            Rule::FeedbackLoop => "GL 4.6 §9.3.1: rendering feedback loop, results undefined",
            Rule::IncompleteFramebuffer => "GL 4.6 §9.4.2, §9.4.4: the framebuffer may be reported incomplete (implementation-dependent), and a command on it then does nothing",
            Rule::MergedAlternatives => "more alternatives than the oracle tracks per texel; merged into their hull",
            Rule::UndefinedContents => "GL 4.6 §8.5: storage never written has undefined contents",
            Rule::Unmodelled => "outside what the oracle models (see the lint)",
            Rule::ClippedVertex => "GL 4.6 §13.7: a vertex made by clipping is snapped like any other; coverage near a clipped edge and the clipped depth depend on where",
            Rule::BlitOverlap => "GL 4.6 §18.3.1: blit overlapping itself in one buffer, undefined in every buffer it writes",
        }
    }
}

/// A set of rules, as a bit set.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rules(pub u32);

impl Rules {
    pub const NONE: Rules = Rules(0);

    pub fn one(r: Rule) -> Rules {
        Rules(1 << r as u32)
    }

    pub fn with(self, r: Rule) -> Rules {
        Rules(self.0 | 1 << r as u32)
    }

    pub fn union(self, o: Rules) -> Rules {
        Rules(self.0 | o.0)
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    pub fn contains(self, r: Rule) -> bool {
        self.0 & (1 << r as u32) != 0
    }

    /// The rules in the set, in declaration order.
    pub fn iter(self) -> impl Iterator<Item = Rule> {
        ALL_RULES.into_iter().filter(move |r| self.contains(*r))
    }
}

const ALL_RULES: [Rule; 19] = [
    Rule::FillRuleTie,
    Rule::FloatPrecision,
    Rule::FloatConversion,
    Rule::NormalizedConversion,
    Rule::BlendPrecision,
    Rule::DepthConversion,
    Rule::DepthNotInvariant,
    Rule::BlitLinearClamp,
    Rule::BlitNearestTie,
    Rule::BlitSourceOutside,
    Rule::TexelSelection,
    Rule::MipmapFilter,
    Rule::FeedbackLoop,
    Rule::IncompleteFramebuffer,
    Rule::MergedAlternatives,
    Rule::UndefinedContents,
    Rule::Unmodelled,
    Rule::ClippedVertex,
    Rule::BlitOverlap,
];
