//! The exchange plan: what the master moves between the FMUs at a communication point, laid
//! out once at set-up so that the stepping loop only copies between prepared buffers.
//!
//! A plan is a list of [`Action`]s in schedule order. A `Get` reads outputs of one component
//! into the master's value slots ([`Values`]) with one call per kind; a `Set` copies values
//! from their slots into a batch and writes it with one call per kind.
//!
//! Recorded variables ride on the reads the exchange makes anyway:
//! - a recorded output that the exchange reads, at a point after which no input it depends on
//!   directly is written, is taken from its slot (no call at all);
//! - any other recorded variable is appended to the last read of its component after which no
//!   input it depends on is written (variables that are not outputs are taken to depend on
//!   every input), or, failing that, to one read of the component at the end of the plan.
//!
//! A `Get` reads its recorded variables only at output points (and, for components at their
//! own step, at each of their points), and its exchanged outputs at every point.

use crate::description::ValueKind;
use crate::error::Result;
use crate::fmu::{Fmu, Instance};
use crate::graph::Step;
use crate::output::{ColumnKind, RowBlock, Schema};

/// The master's value slots of one communication point, by kind.
#[derive(Clone, Default)]
pub(crate) struct Values {
    pub r: Vec<f64>,
    pub i: Vec<i32>,
    pub b: Vec<bool>,
}

/// Value references of one kind read by a `Get`: the exchanged outputs first (`ex` of them),
/// then the recorded-only variables; their slots are `first .. first + vrs.len()`.
#[derive(Clone, Default)]
struct Reads {
    vrs: Vec<u32>,
    ex: usize,
    first: usize,
}

impl Reads {
    fn n(&self, full: bool) -> usize {
        if full {
            self.vrs.len()
        } else {
            self.ex
        }
    }
}

pub(crate) struct GetAction {
    comp: usize,
    r: Reads,
    i: Reads,
    b: Reads,
}

/// Inputs of one component written together; `*_src` are the slots (or, for CSV inputs, the
/// table columns) the values come from.
#[derive(Default)]
pub(crate) struct SetBatch {
    pub r_vrs: Vec<u32>,
    pub r_src: Vec<usize>,
    pub r_buf: Vec<f64>,
    pub i_vrs: Vec<u32>,
    pub i_src: Vec<usize>,
    pub i_buf: Vec<i32>,
    pub b_vrs: Vec<u32>,
    pub b_src: Vec<usize>,
    pub b_buf: Vec<bool>,
}

impl SetBatch {
    pub fn push(&mut self, kind: ValueKind, vr: u32, src: usize) {
        match kind {
            ValueKind::Real => {
                self.r_vrs.push(vr);
                self.r_src.push(src);
                self.r_buf.push(0.0);
            }
            ValueKind::Integer => {
                self.i_vrs.push(vr);
                self.i_src.push(src);
                self.i_buf.push(0);
            }
            ValueKind::Boolean => {
                self.b_vrs.push(vr);
                self.b_src.push(src);
                self.b_buf.push(false);
            }
            ValueKind::String => {}
        }
    }

    #[must_use]
    pub fn len(&self) -> usize {
        self.r_vrs.len() + self.i_vrs.len() + self.b_vrs.len()
    }

    /// Writes the batch (its buffers already filled).
    pub fn write(&self, inst: &mut Instance) -> Result<()> {
        inst.set_real(&self.r_vrs, &self.r_buf)?;
        inst.set_integer(&self.i_vrs, &self.i_buf)?;
        inst.set_boolean(&self.b_vrs, &self.b_buf)
    }
}

pub(crate) enum Action {
    Get(GetAction),
    Set(usize, SetBatch),
}

/// Where each recorded column's value sits among the slots, by kind of column, as runs of
/// consecutive slots `(first, len)` (the recorded-only variables of a read are laid out in
/// column order, so a whole component's outputs are a few runs).
#[derive(Default)]
struct Gather {
    r: Vec<(usize, usize)>,
    i: Vec<(usize, usize)>,
    b: Vec<(usize, usize)>,
}

/// Appends `slot` to a list of runs.
fn push_run(runs: &mut Vec<(usize, usize)>, slot: usize) {
    match runs.last_mut() {
        Some((first, len)) if *first + *len == slot => *len += 1,
        _ => runs.push((slot, 1)),
    }
}

/// Copies the runs of `from` to the end of `to` (which has room).
#[inline]
fn gather<T: Copy>(to: &mut Vec<T>, from: &[T], runs: &[(usize, usize)]) {
    for &(first, len) in runs {
        to.extend_from_slice(&from[first..first + len]);
    }
}

/// A variable to record: component, value reference, kind, column name.
pub(crate) struct Recorded {
    pub comp: usize,
    pub vr: u32,
    pub kind: ValueKind,
    pub name: String,
    /// Whether it is an output (and so declares what it depends on directly).
    pub is_output: bool,
}

/// The connected ports of a system, as the plan needs them.
pub(crate) struct Ports<'a> {
    pub fmus: &'a [std::sync::Arc<Fmu>],
    /// Per component, per graph output / input: (value reference, kind).
    pub outputs: &'a [Vec<(u32, ValueKind)>],
    pub inputs: &'a [Vec<(u32, ValueKind)>],
    /// Connections: (component, output index) -> (component, input index).
    pub edges: &'a [Edge],
}

/// A connection: (component, output index) -> (component, input index).
pub(crate) type Edge = ((usize, usize), (usize, usize));

/// The exchange and recording of a system, laid out.
pub(crate) struct ExchangePlan {
    pub actions: Vec<Action>,
    pub values: Values,
    pub schema: Schema,
    gather: Gather,
    /// The largest Boolean batch (FMI 2.0 needs scratch space for it).
    pub max_bool_batch: usize,
}

impl ExchangePlan {
    /// Lays out `steps` and the recorded variables `rec` (in column order).
    pub fn build(ports: &Ports<'_>, steps: &[Step], rec: &[Recorded]) -> ExchangePlan {
        let mut b = Builder::new(ports, steps);
        let places: Vec<Place> = rec.iter().map(|v| b.place(v)).collect();
        let mut slots = b.layout();
        let actions = b.resolve_sets(&mut slots);
        let mut schema = Schema::default();
        let mut gather = Gather::default();
        for (v, place) in rec.iter().zip(places) {
            let slot = slots.of(&actions, place);
            let (kind, list) = match v.kind {
                ValueKind::Integer => (ColumnKind::Integer, &mut gather.i),
                ValueKind::Boolean => (ColumnKind::Boolean, &mut gather.b),
                _ => (ColumnKind::Real, &mut gather.r),
            };
            schema.push(v.name.clone(), kind);
            push_run(list, slot);
        }
        let max_bool_batch = b.max_bool_batch;
        ExchangePlan {
            actions,
            values: slots.values,
            schema,
            gather,
            max_bool_batch,
        }
    }

    /// Appends the recorded values as a row at time `t` (the block has room).
    #[inline]
    pub fn gather_row(&self, t: f64, block: &mut RowBlock) {
        let v = &self.values;
        block.time.push(t);
        gather(&mut block.real, &v.r, &self.gather.r);
        gather(&mut block.int, &v.i, &self.gather.i);
        gather(&mut block.boolean, &v.b, &self.gather.b);
    }

    /// Runs the plan for the components with `at[c]`; `full[c]`: also read their recorded
    /// variables.
    #[inline]
    pub fn exchange(&mut self, insts: &mut [Instance], at: &[bool], full: &[bool]) -> Result<()> {
        let v = &mut self.values;
        for a in &mut self.actions {
            match a {
                Action::Get(g) => {
                    if !at[g.comp] {
                        continue;
                    }
                    let f = full[g.comp];
                    let inst = &mut insts[g.comp];
                    let (r, i, b) = (&g.r, &g.i, &g.b);
                    let (nr, ni, nb) = (r.n(f), i.n(f), b.n(f));
                    inst.get_real(&r.vrs[..nr], &mut v.r[r.first..r.first + nr])?;
                    inst.get_integer(&i.vrs[..ni], &mut v.i[i.first..i.first + ni])?;
                    inst.get_boolean(&b.vrs[..nb], &mut v.b[b.first..b.first + nb])?;
                }
                Action::Set(comp, s) => {
                    if !at[*comp] {
                        continue;
                    }
                    for (d, &k) in s.r_buf.iter_mut().zip(&s.r_src) {
                        *d = v.r[k];
                    }
                    for (d, &k) in s.i_buf.iter_mut().zip(&s.i_src) {
                        *d = v.i[k];
                    }
                    for (d, &k) in s.b_buf.iter_mut().zip(&s.b_src) {
                        *d = v.b[k];
                    }
                    s.write(&mut insts[*comp])?;
                }
            }
        }
        Ok(())
    }
}

impl ExchangePlan {
    /// The bench floor: the plan's FMI calls alone (reads of the exchanged outputs, writes of
    /// the batches as they are), without copying values between slots.
    pub fn fmi_calls_only(&mut self, insts: &mut [Instance]) -> Result<()> {
        let v = &mut self.values;
        for a in &mut self.actions {
            match a {
                Action::Get(g) => {
                    let inst = &mut insts[g.comp];
                    let (r, i, b) = (&g.r, &g.i, &g.b);
                    inst.get_real(&r.vrs[..r.ex], &mut v.r[r.first..r.first + r.ex])?;
                    inst.get_integer(&i.vrs[..i.ex], &mut v.i[i.first..i.first + i.ex])?;
                    inst.get_boolean(&b.vrs[..b.ex], &mut v.b[b.first..b.first + b.ex])?;
                }
                Action::Set(comp, s) => s.write(&mut insts[*comp])?,
            }
        }
        Ok(())
    }
}

/// Where a recorded variable is read: the exchanged output `index` of kind `kind` in action
/// `action`, or the recorded-only variable `index` of that kind in it.
#[derive(Clone, Copy)]
struct Place {
    action: usize,
    kind: ValueKind,
    index: usize,
    exchanged: bool,
}

/// A schedule step before layout: the ports it moves, by graph index.
enum Draft {
    Get {
        comp: usize,
        outputs: Vec<usize>,
        extra: [Vec<u32>; 3],
    },
    Set {
        comp: usize,
        inputs: Vec<usize>,
    },
}

fn kind_slot(k: ValueKind) -> usize {
    match k {
        ValueKind::Integer => 1,
        ValueKind::Boolean => 2,
        _ => 0,
    }
}

struct Builder<'a> {
    ports: &'a Ports<'a>,
    drafts: Vec<Draft>,
    /// The read appended for a component's recorded variables, if one was needed.
    tail: Vec<Option<usize>>,
    max_bool_batch: usize,
}

impl<'a> Builder<'a> {
    fn new(ports: &'a Ports<'a>, steps: &[Step]) -> Builder<'a> {
        let drafts = steps
            .iter()
            .map(|s| match s {
                Step::Get { comp, outputs } => Draft::Get {
                    comp: *comp,
                    outputs: outputs.clone(),
                    extra: Default::default(),
                },
                Step::Set { comp, inputs } => Draft::Set {
                    comp: *comp,
                    inputs: inputs.clone(),
                },
            })
            .collect();
        Builder {
            ports,
            drafts,
            tail: vec![None; ports.fmus.len()],
            max_bool_batch: 0,
        }
    }

    /// Whether `v` is final once action `k` has run: no later write of its component sets an
    /// input it depends on directly.
    fn final_after(&self, k: usize, v: &Recorded) -> bool {
        self.drafts[k + 1..].iter().all(|d| match d {
            Draft::Set { comp, inputs } if *comp == v.comp => inputs.iter().all(|&i| {
                let (vi, _) = self.ports.inputs[v.comp][i];
                v.is_output && !self.ports.fmus[v.comp].output_depends_on(v.vr, vi)
            }),
            _ => true,
        })
    }

    fn place(&mut self, v: &Recorded) -> Place {
        let c = v.comp;
        let gets = (0..self.drafts.len())
            .rev()
            .filter(|&k| matches!(&self.drafts[k], Draft::Get { comp, .. } if *comp == c));
        let mut last_final = None;
        for k in gets {
            if !self.final_after(k, v) {
                break;
            }
            if let Draft::Get { outputs, .. } = &self.drafts[k] {
                let mut same_kind = outputs
                    .iter()
                    .map(|&o| self.ports.outputs[c][o])
                    .filter(|(_, kind)| kind_slot(*kind) == kind_slot(v.kind));
                if let Some(index) = same_kind.position(|(vr, _)| vr == v.vr) {
                    return Place {
                        action: k,
                        kind: v.kind,
                        index,
                        exchanged: true,
                    };
                }
            }
            last_final.get_or_insert(k);
        }
        let k = match last_final {
            Some(k) => k,
            None => *self.tail[c].get_or_insert_with(|| {
                self.drafts.push(Draft::Get {
                    comp: c,
                    outputs: Vec::new(),
                    extra: Default::default(),
                });
                self.drafts.len() - 1
            }),
        };
        let Draft::Get { extra, .. } = &mut self.drafts[k] else {
            unreachable!("recorded variables are placed on reads")
        };
        let list = &mut extra[kind_slot(v.kind)];
        let index = list.iter().position(|&x| x == v.vr).unwrap_or_else(|| {
            list.push(v.vr);
            list.len() - 1
        });
        Place {
            action: k,
            kind: v.kind,
            index,
            exchanged: false,
        }
    }

    /// Gives every read its slots and makes the `Get` actions.
    fn layout(&mut self) -> Slots {
        let mut slots = Slots::default();
        let n_comp = self.ports.fmus.len();
        slots.of_output = self
            .ports
            .outputs
            .iter()
            .map(|o| vec![0; o.len()])
            .collect();
        slots.gets = (0..self.drafts.len()).map(|_| None).collect();
        for (k, d) in self.drafts.iter().enumerate() {
            let Draft::Get {
                comp,
                outputs,
                extra,
            } = d
            else {
                continue;
            };
            let c = *comp;
            debug_assert!(c < n_comp);
            let mut reads: [Reads; 3] = Default::default();
            for &o in outputs {
                let (vr, kind) = self.ports.outputs[c][o];
                if kind == ValueKind::String {
                    continue;
                }
                let r = &mut reads[kind_slot(kind)];
                r.vrs.push(vr);
                r.ex += 1;
            }
            for (r, more) in reads.iter_mut().zip(extra) {
                r.vrs.extend_from_slice(more);
            }
            let lens = [
                slots.values.r.len(),
                slots.values.i.len(),
                slots.values.b.len(),
            ];
            for (j, r) in reads.iter_mut().enumerate() {
                r.first = lens[j];
            }
            slots.values.r.resize(lens[0] + reads[0].vrs.len(), 0.0);
            slots.values.i.resize(lens[1] + reads[1].vrs.len(), 0);
            slots.values.b.resize(lens[2] + reads[2].vrs.len(), false);
            let mut seen = [0usize; 3];
            for &o in outputs {
                let kind = self.ports.outputs[c][o].1;
                if kind == ValueKind::String {
                    continue;
                }
                let j = kind_slot(kind);
                slots.of_output[c][o] = reads[j].first + seen[j];
                seen[j] += 1;
            }
            self.max_bool_batch = self.max_bool_batch.max(reads[2].vrs.len());
            let [r, i, b] = reads;
            slots.gets[k] = Some(GetAction { comp: c, r, i, b });
        }
        slots
    }

    /// Makes the actions in schedule order, each `Set` taking its values from its sources'
    /// slots.
    fn resolve_sets(&mut self, slots: &mut Slots) -> Vec<Action> {
        let mut src = self
            .ports
            .inputs
            .iter()
            .map(|v| vec![None; v.len()])
            .collect::<Vec<Vec<Option<(usize, usize)>>>>();
        for &((a, o), (b, i)) in self.ports.edges {
            src[b][i] = Some((a, o));
        }
        let mut actions = Vec::with_capacity(self.drafts.len());
        for (k, d) in self.drafts.iter().enumerate() {
            match d {
                Draft::Get { .. } => {
                    actions.push(Action::Get(slots.gets[k].take().expect("laid out")));
                }
                Draft::Set { comp, inputs } => {
                    let c = *comp;
                    let mut batch = SetBatch::default();
                    for &i in inputs {
                        let (vr, kind) = self.ports.inputs[c][i];
                        let (a, o) = src[c][i].expect("a scheduled input has a source");
                        batch.push(kind, vr, slots.of_output[a][o]);
                    }
                    self.max_bool_batch = self.max_bool_batch.max(batch.b_vrs.len());
                    actions.push(Action::Set(c, batch));
                }
            }
        }
        actions
    }
}

/// The slots laid out: the values, each connected output's slot, and the reads.
#[derive(Default)]
struct Slots {
    values: Values,
    of_output: Vec<Vec<usize>>,
    gets: Vec<Option<GetAction>>,
}

impl Slots {
    /// The slot of a placed recorded variable.
    fn of(&self, actions: &[Action], p: Place) -> usize {
        let Action::Get(g) = &actions[p.action] else {
            unreachable!("recorded variables are placed on reads")
        };
        let r = match kind_slot(p.kind) {
            1 => &g.i,
            2 => &g.b,
            _ => &g.r,
        };
        r.first + if p.exchanged { p.index } else { r.ex + p.index }
    }
}
