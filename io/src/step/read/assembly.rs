//! Assemblies: where representations placed in others put their bodies.

use super::Reader;
use crate::step::part21::Param;
use crate::IoError;
use knotwork::geometry::Placement;
use std::collections::HashMap;

impl Reader<'_> {
    /// Where an assembly puts its bodies: every body (by instance id) with each
    /// placement of it in world coordinates, found by walking down from the root
    /// representations through representation relationships with a transformation
    /// (`ITEM_DEFINED_TRANSFORMATION`: the child's placement onto the parent's) and
    /// mapped items. Empty for a file without either (its bodies are where they are).
    pub(super) fn assembly(&self) -> Result<Vec<(u64, Placement)>, IoError> {
        // child representation -> (parent representation, child-to-parent placement)
        let mut up: Vec<(u64, u64, Placement)> = Vec::new();
        let mut items: HashMap<u64, Vec<u64>> = HashMap::new();
        for i in &self.x.instances {
            // a representation: (name, items, context) as its first record (or its
            // REPRESENTATION record when complex)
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
            if let Some(Param::List(l)) = rep.and_then(|r| r.get(1)) {
                let ids = l
                    .iter()
                    .filter_map(|p| match p {
                        Param::Ref(r) => Some(*r),
                        _ => None,
                    })
                    .collect();
                items.insert(i.id, ids);
            }
        }
        for i in &self.x.instances {
            if let (Some(rr), Some(t)) = (
                i.record("REPRESENTATION_RELATIONSHIP"),
                i.record("REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION"),
            ) {
                if rr.len() != 4 || t.len() != 1 {
                    return Err(self.g.error(
                        i,
                        "a representation relationship with the wrong number of attributes",
                    ));
                }
                let (mut child, mut parent) = (
                    self.g.reference(i, &rr[2], "rep_1")?,
                    self.g.reference(i, &rr[3], "rep_2")?,
                );
                let ti = self
                    .g
                    .get(i, self.g.reference(i, &t[0], "the transformation")?)?;
                let tp = self.g.simple(ti, "ITEM_DEFINED_TRANSFORMATION", 4)?;
                let (a, b) = (
                    self.g.reference(ti, &tp[2], "transform_item_1")?,
                    self.g.reference(ti, &tp[3], "transform_item_2")?,
                );
                // item 1 belongs to rep_1 (the child, by the usual convention); some
                // writers swap the two representations
                let holds =
                    |rep: u64, item: u64| items.get(&rep).is_some_and(|l| l.contains(&item));
                if holds(parent, a) && holds(child, b) {
                    std::mem::swap(&mut child, &mut parent);
                }
                let m = Placement::new(self.g.placement3(a, ti)?, self.g.placement3(b, ti)?);
                up.push((child, parent, m));
            }
            if i.records[0].0 == "MAPPED_ITEM" && !i.is_complex() {
                let p = self.g.simple(i, "MAPPED_ITEM", 3)?;
                let map = self
                    .g
                    .get(i, self.g.reference(i, &p[1], "the mapping source")?)?;
                let mp = self.g.simple(map, "REPRESENTATION_MAP", 2)?;
                let origin = self
                    .g
                    .placement3(self.g.reference(map, &mp[0], "the mapping origin")?, map)?;
                let mapped = self.g.reference(map, &mp[1], "the mapped representation")?;
                let target = self
                    .g
                    .placement3(self.g.reference(i, &p[2], "the mapping target")?, i)?;
                // the representation holding the mapped item is the parent
                for (&rep, l) in &items {
                    if l.contains(&i.id) {
                        up.push((mapped, rep, Placement::new(origin, target)));
                    }
                }
            }
        }
        if up.is_empty() {
            return Ok(Vec::new());
        }
        let children: std::collections::HashSet<u64> = up.iter().map(|u| u.0).collect();
        let mut roots: Vec<u64> = items
            .keys()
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
                let i = self.x.get(rep).unwrap_or(&self.x.instances[0]);
                return Err(self.g.error(
                    i,
                    "an assembly nests too deeply (a cycle of representations?)",
                ));
            }
            for &item in items.get(&rep).map(Vec::as_slice).unwrap_or(&[]) {
                if let Some(i) = self.x.get(item) {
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
        Ok(out)
    }
}
