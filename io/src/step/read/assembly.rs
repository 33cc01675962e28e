//! Assemblies: where representations placed in others put their bodies.

use super::Reader;
use crate::step::geometry::StepGeometry;
use crate::step::part21::{Exchange, Instance, Param};
use crate::IoError;
use knotwork::geometry::Placement;
use std::collections::HashMap;

/// A representation: its items and the context they are in.
#[derive(Debug, Clone)]
pub(super) struct Representation {
    pub items: Vec<u64>,
    pub context: Option<u64>,
}

/// Every representation of the file by id: the simple instances named
/// `..._REPRESENTATION` (but the two that are not representations) and the complex ones
/// with a `REPRESENTATION` record; their attributes are (name, items, context).
pub(super) fn representations(x: &Exchange) -> HashMap<u64, Representation> {
    let mut out = HashMap::new();
    for i in &x.instances {
        let rep = if i.is_complex() {
            i.record("REPRESENTATION")
        } else if i.records[0].0.ends_with("REPRESENTATION")
            && i.records[0].0 != "SHAPE_DEFINITION_REPRESENTATION"
            && i.records[0].0 != "DEFINITIONAL_REPRESENTATION"
        {
            Some(&i.records[0].1[..])
        } else {
            None
        };
        let Some(rep) = rep else { continue };
        if let Some(Param::List(l)) = rep.get(1) {
            let items = l
                .iter()
                .filter_map(|p| match p {
                    Param::Ref(r) => Some(*r),
                    _ => None,
                })
                .collect();
            let context = match rep.get(2) {
                Some(Param::Ref(c)) => Some(*c),
                _ => None,
            };
            out.insert(i.id, Representation { items, context });
        }
    }
    out
}

impl Reader<'_> {
    /// Where an assembly puts its bodies: every body (by instance id) with each
    /// placement of it in world coordinates, found by walking down from the root
    /// representations through representation relationships with a transformation
    /// (`ITEM_DEFINED_TRANSFORMATION`: the child's placement onto the parent's) and
    /// mapped items. Empty for a file without either (its bodies are where they are).
    pub(super) fn assembly(&self) -> Result<Vec<(u64, Placement)>, IoError> {
        // child representation -> (parent representation, child-to-parent placement)
        let mut up: Vec<(u64, u64, Placement)> = Vec::new();
        let mut placed = false;
        let reps = &self.reps;
        let assemblies = self.assembly_of_relationships();
        let holds = |rep: u64, item: u64| reps.get(&rep).is_some_and(|r| r.items.contains(&item));
        // a placement read in the units of the representation it belongs to
        let placement = |id: u64, from: &Instance, rep: u64| {
            let c = reps
                .get(&rep)
                .and_then(|r| r.context)
                .and_then(|c| self.contexts.get(&c));
            let g = StepGeometry {
                length: c.and_then(|c| c.length_mm).unwrap_or(1.0) / self.units.mm(),
                angle_unit: c.map_or(1.0, |c| c.angle),
                ..self.geometry
            };
            g.placement3(id, from)
        };
        for i in &self.exchange.instances {
            if let (Some(rr), Some(t)) = (
                i.record("REPRESENTATION_RELATIONSHIP"),
                i.record("REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION"),
            ) {
                if rr.len() != 4 || t.len() != 1 {
                    return Err(self.geometry.error(
                        i,
                        "a representation relationship with the wrong number of attributes",
                    ));
                }
                let (rep_1, rep_2) = (
                    self.geometry.reference(i, &rr[2], "rep_1")?,
                    self.geometry.reference(i, &rr[3], "rep_2")?,
                );
                let ti = self
                    .geometry
                    .get(i, self.geometry.reference(i, &t[0], "the transformation")?)?;
                let tp = self.geometry.simple(ti, "ITEM_DEFINED_TRANSFORMATION", 4)?;
                let (a, b) = (
                    self.geometry.reference(ti, &tp[2], "transform_item_1")?,
                    self.geometry.reference(ti, &tp[3], "transform_item_2")?,
                );
                // which is the assembly: the product structure says (the relating
                // product of the usage the relationship is the shape of); without one,
                // rep_1 is the component, unless the items say the two are swapped
                let (child, parent) = match assemblies.get(&i.id) {
                    Some(&p) if p == rep_1 => (rep_2, rep_1),
                    Some(_) => (rep_1, rep_2),
                    None if holds(rep_2, a) && holds(rep_1, b) => (rep_2, rep_1),
                    None => (rep_1, rep_2),
                };
                // the component's frame is the item it holds (else the item in its
                // position), the assembly's the other
                let (fc, fp) = if holds(child, a) || holds(parent, b) {
                    (a, b)
                } else if holds(child, b) || holds(parent, a) || child == rep_2 {
                    (b, a)
                } else {
                    (a, b)
                };
                let m = Placement::new(placement(fc, ti, child)?, placement(fp, ti, parent)?);
                up.push((child, parent, m));
                placed = true;
            } else if let Some(p) = i
                .record("SHAPE_REPRESENTATION_RELATIONSHIP")
                .filter(|p| p.len() == 4)
            {
                // two representations of one shape (a product's and its B-rep's): the
                // second is wherever the first is placed
                let (a, b) = (
                    self.geometry.reference(i, &p[2], "rep_1")?,
                    self.geometry.reference(i, &p[3], "rep_2")?,
                );
                if a != b {
                    up.push((b, a, Placement::IDENTITY));
                }
            }
            if i.records[0].0 == "MAPPED_ITEM" && !i.is_complex() {
                let p = self.geometry.simple(i, "MAPPED_ITEM", 3)?;
                let map = self
                    .geometry
                    .get(i, self.geometry.reference(i, &p[1], "the mapping source")?)?;
                let mp = self.geometry.simple(map, "REPRESENTATION_MAP", 2)?;
                let mapped = self
                    .geometry
                    .reference(map, &mp[1], "the mapped representation")?;
                let origin = self.geometry.reference(map, &mp[0], "the mapping origin")?;
                let origin = placement(origin, map, mapped)?;
                let target = self.geometry.reference(i, &p[2], "the mapping target")?;
                // the representation holding the mapped item is the parent
                for (&rep, r) in reps {
                    if r.items.contains(&i.id) {
                        let target = placement(target, i, rep)?;
                        up.push((mapped, rep, Placement::new(origin, target)));
                        placed = true;
                    }
                }
            }
        }
        // without a placement anywhere, every body is where its representation puts it
        if !placed {
            return Ok(Vec::new());
        }
        // the roots are the top assemblies: parents that are no one's child (a
        // representation related to nothing, which some writers add beside the product
        // structure, places nothing; a body only it holds is kept where it is)
        let children: std::collections::HashSet<u64> = up.iter().map(|u| u.0).collect();
        let parents: std::collections::HashSet<u64> = up.iter().map(|u| u.1).collect();
        let mut roots: Vec<u64> = parents
            .iter()
            .copied()
            .filter(|r| !children.contains(r))
            .collect();
        roots.sort_unstable();
        let mut out = Vec::new();
        let mut stack: Vec<(u64, Placement, usize)> = roots
            .into_iter()
            .map(|r| (r, Placement::IDENTITY, 0))
            .collect();
        while let Some((rep, m, depth)) = stack.pop() {
            if depth > 32 || out.len() > 1_000_000 {
                let i = self
                    .exchange
                    .get(rep)
                    .unwrap_or(&self.exchange.instances[0]);
                return Err(self.geometry.error(
                    i,
                    "an assembly nests too deeply (a cycle of representations?)",
                ));
            }
            for &item in reps.get(&rep).map(|r| r.items.as_slice()).unwrap_or(&[]) {
                if let Some(i) = self.exchange.get(item) {
                    if matches!(
                        i.records[0].0.as_str(),
                        "MANIFOLD_SOLID_BREP" | "BREP_WITH_VOIDS" | "SHELL_BASED_SURFACE_MODEL"
                    ) {
                        out.push((item, m));
                    }
                }
            }
            for (child, parent, t) in &up {
                if *parent == rep {
                    stack.push((*child, t.then(&m), depth + 1));
                }
            }
        }
        out.sort_by_key(|(b, _)| *b);
        // one body reached twice with the same placement (two paths to one
        // representation) is one body
        let mut kept: Vec<(u64, Placement)> = Vec::with_capacity(out.len());
        for (b, m) in out {
            let group = kept.iter().rev().take_while(|(k, _)| *k == b);
            if !group.clone().any(|(_, n)| *n == m) {
                kept.push((b, m));
            }
        }
        Ok(kept)
    }

    /// For each representation relationship that is the shape of an assembly usage
    /// (`CONTEXT_DEPENDENT_SHAPE_REPRESENTATION` of a `NEXT_ASSEMBLY_USAGE_OCCURRENCE`),
    /// the representation of the assembly: the shape of the usage's relating product
    /// definition.
    fn assembly_of_relationships(&self) -> HashMap<u64, u64> {
        let x = self.exchange;
        let refs = |i: &Instance, name: &str, k: usize| -> Option<u64> {
            match i.record(name)?.get(k)? {
                Param::Ref(r) => Some(*r),
                _ => None,
            }
        };
        // what a PRODUCT_DEFINITION_SHAPE is the shape of
        let shape_of = |pds: u64| {
            x.get(pds)
                .and_then(|i| refs(i, "PRODUCT_DEFINITION_SHAPE", 2))
        };
        let mut rep_of_definition = HashMap::new();
        for i in &x.instances {
            if let (Some(pds), Some(rep)) = (
                refs(i, "SHAPE_DEFINITION_REPRESENTATION", 0),
                refs(i, "SHAPE_DEFINITION_REPRESENTATION", 1),
            ) {
                if let Some(pd) = shape_of(pds) {
                    rep_of_definition.insert(pd, rep);
                }
            }
        }
        let mut out = HashMap::new();
        for i in &x.instances {
            let (Some(rr), Some(pds)) = (
                refs(i, "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION", 0),
                refs(i, "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION", 1),
            ) else {
                continue;
            };
            let Some(usage) = shape_of(pds).and_then(|u| x.get(u)) else {
                continue;
            };
            if let Some(rep) = refs(usage, "NEXT_ASSEMBLY_USAGE_OCCURRENCE", 3)
                .and_then(|pd| rep_of_definition.get(&pd))
            {
                out.insert(rr, *rep);
            }
        }
        out
    }
}
