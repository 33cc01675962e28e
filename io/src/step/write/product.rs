//! The product chain OCCT needs to import anything, the units and uncertainty context,
//! and the data section that ties the bodies to it.

use super::*;

impl<'m> Writer<'m> {
    pub(super) fn header(&mut self, o: &WriteOptions) {
        let out = &mut self.out;
        out.push_str("ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('knotwork model'),'2;1');\n");
        out.push_str("FILE_NAME(");
        push_string(out, &o.name);
        out.push(',');
        push_string(out, &o.timestamp);
        out.push_str(",(''),(''),'knotwork ");
        out.push_str(env!("CARGO_PKG_VERSION"));
        out.push_str("','knotwork','');\n");
        out.push_str(
            "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n",
        );
    }

    /// Units, uncertainty and the 3D context; returns the context's id.
    pub(super) fn context(&mut self, units: Units) -> u64 {
        let length = match units.si_prefix() {
            Ok(prefix) => {
                let prefix = prefix.map_or("$".to_string(), |p| format!(".{p}."));
                self.entity(&format!(
                    "( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT({prefix},.METRE.) )"
                ))
            }
            Err(mm_per_unit) => {
                let mm = self.entity("( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )");
                let m = self.begin();
                self.out
                    .push_str("LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(");
                self.real(mm_per_unit);
                let _ = write!(self.out, "),#{mm})");
                self.end();
                let dim = self.entity("DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.)");
                let name = match units {
                    Units::Ft => "FOOT",
                    Units::Yd => "YARD",
                    Units::Mil => "MIL",
                    _ => "INCH",
                };
                self.entity(&format!(
                    "( CONVERSION_BASED_UNIT('{name}',#{m}) LENGTH_UNIT() NAMED_UNIT(#{dim}) )"
                ))
            }
        };
        let angle = self.entity("( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )");
        let solid = self.entity("( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )");
        let u = self.begin();
        self.out
            .push_str("UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(");
        self.real(self.model.tolerance().get());
        let _ = write!(
            self.out,
            "),#{length},'distance_accuracy_value','confusion accuracy')"
        );
        self.end();
        self.entity(&format!(
            "( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{u})) \
             GLOBAL_UNIT_ASSIGNED_CONTEXT((#{length},#{angle},#{solid})) \
             REPRESENTATION_CONTEXT('Context #1','3D Context with UNIT and UNCERTAINTY') )"
        ))
    }

    pub(super) fn data(&mut self, bodies: &Bodies, o: &WriteOptions) -> Result<(), IoError> {
        if bodies.solids.is_empty() && bodies.shells.is_empty() {
            return Err(unwritable(
                "the model",
                "nothing to write: no solids or shells",
            ));
        }
        let app = self
            .entity("APPLICATION_CONTEXT('core data for automotive mechanical design processes')");
        self.entity(&format!(
            "APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#{app})"
        ));
        let pc = self.entity(&format!("PRODUCT_CONTEXT('',#{app},'mechanical')"));
        let id = self.begin();
        self.out.push_str("PRODUCT(");
        push_string(&mut self.out, &o.name);
        self.out.push(',');
        push_string(&mut self.out, &o.name);
        let _ = write!(self.out, ",'',(#{pc}))");
        self.end();
        let product = id;
        self.entity(&format!(
            "PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#{product}))"
        ));
        let pdf = self.entity(&format!("PRODUCT_DEFINITION_FORMATION('','',#{product})"));
        let pdc = self.entity(&format!(
            "PRODUCT_DEFINITION_CONTEXT('part definition',#{app},'design')"
        ));
        let pd = self.entity(&format!("PRODUCT_DEFINITION('design','',#{pdf},#{pdc})"));
        let pds = self.entity(&format!("PRODUCT_DEFINITION_SHAPE('','',#{pd})"));
        let ctx = self.context(o.units);
        self.ctx2d = self.entity(
            "( GEOMETRIC_REPRESENTATION_CONTEXT(2) PARAMETRIC_REPRESENTATION_CONTEXT() \
             REPRESENTATION_CONTEXT('2D SPACE','') )",
        );
        let origin = self.placement3(DVec3::ZERO, DVec3::Z, DVec3::X);
        let mut solids = vec![origin];
        for &s in &bodies.solids {
            solids.push(self.solid(s)?);
        }
        let mut shells = Vec::new();
        for &s in &bodies.shells {
            shells.extend(self.free_shells(s)?);
        }
        let brep = (!bodies.solids.is_empty()).then(|| {
            let id = self.begin();
            self.out.push_str("ADVANCED_BREP_SHAPE_REPRESENTATION('',");
            self.refs(&solids);
            let _ = write!(self.out, ",#{ctx})");
            self.end();
            id
        });
        let surf = (!shells.is_empty()).then(|| {
            let id = self.begin();
            self.out.push_str("SHELL_BASED_SURFACE_MODEL('',");
            self.refs(&shells);
            self.out.push(')');
            self.end();
            self.entity(&format!(
                "MANIFOLD_SURFACE_SHAPE_REPRESENTATION('',(#{origin},#{id}),#{ctx})"
            ))
        });
        let rep = match (brep, surf) {
            (Some(r), None) | (None, Some(r)) => r,
            (Some(b), Some(s)) => {
                let top = self.entity(&format!("SHAPE_REPRESENTATION('',(#{origin}),#{ctx})"));
                for r in [b, s] {
                    self.entity(&format!(
                        "SHAPE_REPRESENTATION_RELATIONSHIP('','',#{top},#{r})"
                    ));
                }
                top
            }
            (None, None) => unreachable!("checked above: some solid or shell is written"),
        };
        self.entity(&format!("SHAPE_DEFINITION_REPRESENTATION(#{pds},#{rep})"));
        self.out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
        Ok(())
    }
}
