//! The per-fragment operations in the spec's order (GL 4.6 §17.3, as dEQP's
//! rrFragmentOperations and softpipe's quad stages do them): each stage runs over the
//! fragment's record and every outcome the pixel may be in (outcome.rs), splitting an outcome
//! where the spec leaves a choice open. The orchestrator is [`Executor::fragment_ops`].

mod color_write;
mod compare;
mod existence;
mod update;
mod write_back;

use smallvec::SmallVec;

use umbra_cases::ir::StencilFace;

use crate::convert;
use crate::draw::{Fragment, Targets};
use crate::execute::Executor;
use crate::memory::ImageId;
use crate::outcome::{self, PixelOutcome};
use crate::range::{Range, Rgba};
use crate::rule::Rules;
use crate::shared_edge::PairRole;
use write_back::Changed;

/// One outcome as the fragment meets it, with what the tests decided for it.
#[derive(Debug, Clone)]
pub(crate) struct Lane {
    pub outcome: PixelOutcome,
    /// Index into [`FragmentRecord::faces`].
    pub face: usize,
    pub stencil_pass: bool,
    pub depth_pass: bool,
}

pub(crate) type Lanes = Vec<Lane>;

impl Lane {
    fn new(outcome: PixelOutcome) -> Lane {
        Lane {
            outcome,
            face: 0,
            stencil_pass: true,
            depth_pass: true,
        }
    }

    /// As [`Lane::new`] made it, the outcome kept.
    fn untested(&mut self) {
        self.face = 0;
        self.stencil_pass = true;
        self.depth_pass = true;
    }

    /// The fragment passed every test: it writes colour.
    pub fn passes(&self) -> bool {
        self.stencil_pass && self.depth_pass
    }
}

/// What the tests decided for a traced fragment, for its trace.
pub(crate) struct Tested {
    /// The stencil test rejects the fragment for some stored value.
    pub stencil_fails: bool,
    /// The depth test rejects it for some stored value.
    pub depth_fails: bool,
    /// It passes both for some stored value.
    pub writes_color: bool,
    /// By draw buffer, when no outcome passed: what it would have written had it passed.
    pub would_write: SmallVec<[Option<Rgba>; 1]>,
    /// The incoming depth, in the depth buffer's format.
    pub incoming: Range,
}

/// What the stages know of one fragment and the state it meets.
pub(crate) struct FragmentRecord<'f> {
    pub fragment: &'f Fragment,
    /// The fragment's face, and the other one when its facing is undecidable.
    pub faces: SmallVec<[StencilFace; 2]>,
    /// The stencil image and its bits, when the test is on.
    pub stencil: Option<(ImageId, u8)>,
    /// The depth image, when the test is on.
    pub depth: Option<ImageId>,
    /// The incoming depth in the depth buffer's format, and the rules that leave it open.
    pub incoming: Range,
    pub incoming_rules: Rules,
    /// The rules that leave the written stencil value open (an open stored value tested as
    /// classes, compare.rs).
    pub stencil_rules: Rules,
    /// By draw buffer: the rules that leave the written colour open.
    pub color_rules: SmallVec<[Rules; 1]>,
    /// By draw buffer when the fragment is traced (else empty), where every outcome rejected
    /// it: the hull of what it would have written had it passed.
    pub would_write: SmallVec<[Option<Rgba>; 1]>,
    /// A depth EQUAL/NOTEQUAL test compared against other geometry.
    pub equal_other_geometry: bool,
    /// The trace's lines, when the pixel is traced.
    pub notes: Option<Vec<String>>,
}

impl Executor<'_> {
    fn fragment_record<'f>(&self, targets: &Targets, f: &'f Fragment) -> FragmentRecord<'f> {
        let stencil = targets
            .stencil
            .filter(|_| self.ctx.stencil.enabled)
            .map(|id| (id, self.memory.image(id).format.stencil_bits()));
        let depth = targets.depth.filter(|_| self.ctx.depth.enabled);
        let traced = self.traced(f.x as u32, f.y as u32);
        let (incoming, incoming_rules) = match depth {
            Some(id) => {
                let format = self.memory.image(id).format;
                // GL 4.6 §17.3.4: fixed-point depth buffers see z_w clamped to [0, 1].
                let (raw, rules) =
                    convert::encode_depth(self.model, format, f.depth.clamp(0.0, 1.0));
                (raw, rules.union(f.depth_rules))
            }
            None => (Range::exact(0.0), Rules::NONE),
        };
        FragmentRecord {
            fragment: f,
            faces: match f.other_face {
                None => SmallVec::from_buf_and_len([f.face, f.face], 1),
                Some(other) => SmallVec::from_buf([f.face, other]),
            },
            stencil,
            depth,
            incoming,
            incoming_rules,
            stencil_rules: Rules::NONE,
            color_rules: SmallVec::from_elem(Rules::NONE, targets.color.len()),
            would_write: if traced {
                SmallVec::from_elem(None, targets.color.len())
            } else {
                SmallVec::new()
            },
            equal_other_geometry: false,
            notes: traced.then(Vec::new),
        }
    }

    /// Applies one fragment (of triangle `tri`, command `index`) to its pixel: the stages in
    /// the spec's order over every outcome of the pixel. `pair`: the fragment's part in a
    /// shared-edge pair. `lanes`: the caller's, kept from one fragment to the next so that a
    /// pixel in one state is read into it in place. Returns true when a depth EQUAL/NOTEQUAL
    /// test compared against other geometry.
    pub(crate) fn fragment_ops(
        &mut self,
        index: usize,
        tri: usize,
        targets: &Targets,
        f: &Fragment,
        pair: Option<PairRole>,
        lanes: &mut Lanes,
    ) -> bool {
        let (x, y) = (f.x as u32, f.y as u32);
        let mut record = self.fragment_record(targets, f);
        if lanes.is_empty() {
            lanes.push(Lane::new(PixelOutcome::default()));
        }
        lanes.truncate(1);
        // A certain fragment on a pixel in one state: one lane, its outcome read where it lies.
        let single = pair.is_none()
            && f.maybe.is_empty()
            && outcome::read_single(&self.memory, &targets.set, x, y, &mut lanes[0].outcome);
        let mut after = if single {
            lanes[0].untested();
            outcome::Outcomes::new()
        } else {
            let before = outcome::take(&mut self.memory, &targets.set, x, y);
            existence::split(before, f, pair, lanes)
        };
        self.stencil_compare(&mut record, lanes);
        self.depth_compare(&mut record, lanes);
        self.stencil_update(&mut record, lanes);
        self.depth_write(&record, lanes);
        self.color_write(targets, &mut record, lanes);
        let stencil_fails = lanes.iter().any(|l| !l.stencil_pass);
        let depth_fails = lanes.iter().any(|l| l.stencil_pass && !l.depth_pass);
        let writes_color = lanes.iter().any(Lane::passes);
        if after.is_empty() && lanes.len() == 1 {
            // One outcome after (which `settle` leaves as it is): written back where it lies,
            // no record of it kept; read where it lies, only what a stage may have changed.
            let changed = if single {
                Changed::by_stages(&record, writes_color, self.ctx.depth.write)
            } else {
                Changed::ALL
            };
            let after = std::slice::from_ref(&lanes[0].outcome);
            self.write_back(targets, (x, y), after, &record, (writes_color, changed));
            // One outcome: no record kept.
            outcome::store(
                &mut self.memory,
                &targets.set,
                x,
                y,
                outcome::Outcomes::new(),
            );
        } else {
            outcome::extend_unique(&mut after, lanes.drain(..).map(|lane| lane.outcome));
            if let Some(role) = pair.filter(|r| !r.first) {
                outcome::settle(&mut after, role.pair);
            }
            self.write_back(
                targets,
                (x, y),
                &after,
                &record,
                (writes_color, Changed::ALL),
            );
            outcome::store(&mut self.memory, &targets.set, x, y, after);
        }
        if let Some(notes) = record.notes {
            let tested = Tested {
                stencil_fails,
                depth_fails,
                writes_color,
                would_write: record.would_write,
                incoming: record.incoming,
            };
            self.trace_fragment(
                index,
                tri,
                (x, y),
                f.maybe,
                &f.face,
                &targets.color,
                (targets.depth, targets.stencil),
                notes,
                tested,
            );
        }
        record.equal_other_geometry
    }
}
