//! Hand-made STEP files with the deviations real exporters produce, one class each,
//! read to the figures of their closed forms: units declared in the many ways files
//! declare them (conversion-based units over a base unit listed elsewhere, SI prefixes,
//! degrees, a part in inches placed in an assembly in mm), text that is not plain
//! Part 21 (trailing commas, lowercase keywords, ISO 8859-1 and UTF-8 bytes), and a
//! cylinder whose side is bounded by its two circles without a seam edge.

use knotwork::tessellate;
use knotwork::tessellate::MeshOptions;
use knotwork::topology::bbox;
use knotwork::topology::check;
use knotwork::topology::mass;
use knotwork::topology::FaceId;
use knotwork_io::step::{read_step, StepModel};
use knotwork_io::units::Units;
use std::f64::consts::PI;

/// A solid cylinder of radius 5 and height 10 on the z axis, its side bounded by its
/// two circles alone (no seam), as Unigraphics and Onshape write it; `units` is the
/// text of the length unit entity `#100` and `extra` more entities (ids from 200).
fn cylinder(units: &str, extra: &str, name: &str) -> String {
    format!(
        "ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('{name}','2026-01-01T00:00:00',(''),(''),'hand','hand','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));
ENDSEC;
DATA;
#1=CARTESIAN_POINT('',(0.,0.,0.));
#2=CARTESIAN_POINT('',(0.,0.,10.));
#3=DIRECTION('',(0.,0.,1.));
#4=DIRECTION('',(1.,0.,0.));
#5=AXIS2_PLACEMENT_3D('',#1,#3,#4);
#6=AXIS2_PLACEMENT_3D('',#2,#3,#4);
#7=CIRCLE('',#5,5.);
#8=CIRCLE('',#6,5.);
#9=CARTESIAN_POINT('',(5.,0.,0.));
#10=CARTESIAN_POINT('',(5.,0.,10.));
#11=VERTEX_POINT('',#9);
#12=VERTEX_POINT('',#10);
#13=EDGE_CURVE('',#11,#11,#7,.T.);
#14=EDGE_CURVE('',#12,#12,#8,.T.);
#15=PLANE('',#5);
#16=PLANE('',#6);
#17=CYLINDRICAL_SURFACE('',#5,5.);
#18=ORIENTED_EDGE('',*,*,#13,.F.);
#19=ORIENTED_EDGE('',*,*,#14,.T.);
#20=EDGE_LOOP('',(#18));
#21=EDGE_LOOP('',(#19));
#22=FACE_OUTER_BOUND('',#20,.T.);
#23=FACE_OUTER_BOUND('',#21,.T.);
#24=ADVANCED_FACE('bottom',(#22),#15,.F.);
#25=ADVANCED_FACE('top',(#23),#16,.T.);
#26=ORIENTED_EDGE('',*,*,#13,.T.);
#27=ORIENTED_EDGE('',*,*,#14,.F.);
#28=EDGE_LOOP('',(#26));
#29=EDGE_LOOP('',(#27));
#30=FACE_OUTER_BOUND('',#28,.T.);
#31=FACE_BOUND('',#29,.T.);
#32=ADVANCED_FACE('side',(#30,#31),#17,.T.);
#33=CLOSED_SHELL('',(#24,#25,#32));
#34=MANIFOLD_SOLID_BREP('{name}',#33);
#35=ADVANCED_BREP_SHAPE_REPRESENTATION('',(#34,#5),#40);
#40=(GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#41))
 GLOBAL_UNIT_ASSIGNED_CONTEXT((#100,#101)) REPRESENTATION_CONTEXT('',''));
#41=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#100,'distance_accuracy_value','');
{units}
#101=(NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.));
{extra}
ENDSEC;
END-ISO-10303-21;
"
    )
}

const MM: &str = "#100=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.));";

/// The cylinder's exact area and volume, in its own unit.
const AREA: f64 = 2.0 * PI * 25.0 + 2.0 * PI * 5.0 * 10.0;
const VOLUME: f64 = PI * 25.0 * 10.0;

fn area_volume(r: &StepModel) -> (f64, f64) {
    let m = &r.model;
    let area = (0..m.counts().faces)
        .map(|f| mass::face_area(m, FaceId::from_index(f)).unwrap())
        .sum();
    let mut volume = 0.0;
    for &s in &r.solids {
        for &sh in &m.solid(s).unwrap().shells {
            assert!(check::check_closed_shell(m, sh).unwrap().is_empty());
            volume += mass::shell_volume(m, sh).unwrap();
        }
    }
    (area, volume)
}

fn assert_cylinder(r: &StepModel, units: Units) {
    assert_eq!(r.units, units);
    assert_eq!(r.solids.len(), 1);
    let (a, v) = area_volume(r);
    assert!((a - AREA).abs() <= 1e-9 * AREA, "area {a} vs {AREA}");
    assert!(
        (v - VOLUME).abs() <= 1e-9 * VOLUME,
        "volume {v} vs {VOLUME}"
    );
}

#[test]
fn a_side_bounded_by_two_circles_gets_a_seam_and_the_repair_is_reported() {
    let r = read_step("band.step", cylinder(MM, "", "band")).unwrap();
    assert_cylinder(&r, Units::Mm);
    let seam = r
        .repairs
        .iter()
        .find(|x| x.what.contains("seam edge added"))
        .expect("the seam is reported");
    assert_eq!((seam.count, seam.entities.as_slice()), (1, &[32u64][..]));
}

#[test]
fn an_inch_defined_over_a_metre_listed_later_is_the_inch() {
    // the base unit of the conversion comes after it in the file, and is a length
    // unit too: the context's unit is the inch all the same
    let units = "#100=(CONVERSION_BASED_UNIT('INCH',#102) LENGTH_UNIT() NAMED_UNIT(#103));
#102=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(0.0254),#104);
#103=DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.);
#104=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT($,.METRE.));";
    let r = read_step("inch.step", cylinder(units, "", "inch")).unwrap();
    assert_cylinder(&r, Units::Inch);
    // the uncertainty is in inches too: 1e-7 inch
    assert!((r.file_uncertainty - 1e-7).abs() <= 1e-20);
}

#[test]
fn si_prefixes_and_conversions_of_conversions_give_the_unit() {
    let cm = "#100=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.CENTI.,.METRE.));";
    assert_cylinder(
        &read_step("cm.step", cylinder(cm, "", "cm")).unwrap(),
        Units::Cm,
    );
    // a foot defined as 12 inches, the inch as 2.54 cm (I-DEAS writes such chains)
    let ft = "#100=(CONVERSION_BASED_UNIT('FOOT',#102) LENGTH_UNIT() NAMED_UNIT(#103));
#102=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(12.),#104);
#103=DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.);
#104=(CONVERSION_BASED_UNIT('INCH',#105) LENGTH_UNIT() NAMED_UNIT(#103));
#105=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(2.54),#106);
#106=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.CENTI.,.METRE.));";
    assert_cylinder(
        &read_step("ft.step", cylinder(ft, "", "ft")).unwrap(),
        Units::Ft,
    );
}

#[test]
fn a_conversion_factor_that_is_not_positive_is_an_error_naming_it() {
    let odd = "#100=(CONVERSION_BASED_UNIT('SPAN',#102) LENGTH_UNIT() NAMED_UNIT(*));
#102=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(0.),#104);
#104=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT($,.METRE.));";
    let e = read_step("odd.step", cylinder(odd, "", "odd")).unwrap_err();
    assert!(e.to_string().contains("#102"), "{e}");
    assert!(e.to_string().contains("positive"), "{e}");
}

#[test]
fn a_length_unit_of_no_common_size_is_scaled_into_mm_and_says_so() {
    let span = "#100=(CONVERSION_BASED_UNIT('SPAN',#102) LENGTH_UNIT() NAMED_UNIT(*));
#102=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(0.5),#104);
#104=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.));";
    let r = read_step("span.step", cylinder(span, "", "span")).unwrap();
    assert_eq!(r.units, Units::Mm);
    let (a, v) = area_volume(&r);
    assert!((a - AREA / 4.0).abs() <= 1e-9 * AREA, "{a}");
    assert!((v - VOLUME / 8.0).abs() <= 1e-9 * VOLUME, "{v}");
    assert!(r
        .repairs
        .iter()
        .any(|x| x.what.contains("scaled") && x.entities == [34]));
}

#[test]
fn angles_in_degrees_scale_the_cone_semi_angle() {
    // a cone of semi-angle 45 degrees in a file whose angle unit is the degree: its
    // apex is at z = -5 for the base radius 5 at z = 0
    let text = cylinder(MM, "", "deg")
        .replace(
            "#101=(NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.));",
            "#101=(CONVERSION_BASED_UNIT('DEGREE',#107) NAMED_UNIT(*) PLANE_ANGLE_UNIT());
#107=PLANE_ANGLE_MEASURE_WITH_UNIT(PLANE_ANGLE_MEASURE(0.0174532925199433),#108);
#108=(NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.));",
        )
        .replace(
            "#17=CYLINDRICAL_SURFACE('',#5,5.);",
            "#17=CONICAL_SURFACE('',#5,5.,45.);",
        )
        .replace("#8=CIRCLE('',#6,5.);", "#8=CIRCLE('',#6,15.);")
        .replace(
            "#10=CARTESIAN_POINT('',(5.,0.,10.));",
            "#10=CARTESIAN_POINT('',(15.,0.,10.));",
        );
    let r = read_step("deg.step", text).unwrap();
    let (_, v) = area_volume(&r);
    // frustum of radii 5 and 15, height 10
    let exact = PI * 10.0 / 3.0 * (25.0 + 75.0 + 225.0);
    assert!((v - exact).abs() <= 1e-9 * exact, "{v} vs {exact}");
}

#[test]
fn a_part_in_inches_placed_by_an_assembly_in_mm_keeps_its_size_and_place() {
    // the part's context is in inches, the assembly's in mm: the model takes the unit
    // of its bodies, and the placement's 100 mm are read as 100 mm
    let inch = "#100=(CONVERSION_BASED_UNIT('INCH',#102) LENGTH_UNIT() NAMED_UNIT(*));
#102=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(25.4),#104);
#104=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.));";
    let assembly = "#200=SHAPE_REPRESENTATION('',(#201),#210);
#201=AXIS2_PLACEMENT_3D('',#202,#3,#4);
#202=CARTESIAN_POINT('',(100.,0.,0.));
#203=(REPRESENTATION_RELATIONSHIP('','',#35,#200) REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#204) SHAPE_REPRESENTATION_RELATIONSHIP());
#204=ITEM_DEFINED_TRANSFORMATION('','',#5,#201);
#210=(GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#211))
 GLOBAL_UNIT_ASSIGNED_CONTEXT((#104,#101)) REPRESENTATION_CONTEXT('',''));
#211=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-05),#104,'distance_accuracy_value','');";
    let r = read_step("asm.step", cylinder(inch, assembly, "asm")).unwrap();
    // one body, in inches: the model is in inches, the placement's 100 mm in inches
    assert_eq!(r.units, Units::Inch);
    let (a, v) = area_volume(&r);
    assert!((a - AREA).abs() <= 1e-9 * AREA && (v - VOLUME).abs() <= 1e-9 * VOLUME);
    let faces: Vec<FaceId> = (0..r.model.counts().faces)
        .map(FaceId::from_index)
        .collect();
    let b = bbox::bounding_box(&r.model, &faces).unwrap();
    assert!(
        (b.min.x - (100.0 / 25.4 - 5.0)).abs() <= 1e-9,
        "{:?}",
        b.min
    );
}

#[test]
fn trailing_commas_lowercase_names_and_8_bit_strings_are_read_and_reported() {
    let text = cylinder(MM, "", "caf\u{e9}")
        .replace(
            "#33=CLOSED_SHELL('',(#24,#25,#32));",
            "#33=closed_shell('',(#24,#25,#32,));",
        )
        .replace("#20=EDGE_LOOP('',(#18));", "#20=Edge_Loop('',(#18,));");
    // the name in ISO 8859-1: one byte for the e-acute
    let mut bytes = text.into_bytes();
    let utf8 = "caf\u{e9}".as_bytes();
    let at = bytes.windows(utf8.len()).position(|w| w == utf8).unwrap();
    bytes.splice(at..at + utf8.len(), b"caf\xe9".iter().copied());
    assert!(std::str::from_utf8(&bytes).is_err());
    let r = read_step("latin1.step", &bytes).unwrap();
    assert_cylinder(&r, Units::Mm);
    let comma = r
        .repairs
        .iter()
        .find(|x| x.what.contains("comma"))
        .expect("trailing commas are reported");
    assert_eq!(comma.count, 2);
    assert!(comma.line.is_some());
    assert!(r.repairs.iter().any(|x| x.what.contains("8859-1")));
}

#[test]
fn surfaces_in_implicit_knot_forms_are_read() {
    // the bottom as a bilinear QUASI_UNIFORM_SURFACE (I-DEAS writes planes so), with
    // knots the form implies
    let text = cylinder(
        MM,
        "#300=CARTESIAN_POINT('',(-6.,-6.,0.));
#301=CARTESIAN_POINT('',(-6.,6.,0.));
#302=CARTESIAN_POINT('',(6.,-6.,0.));
#303=CARTESIAN_POINT('',(6.,6.,0.));",
        "quasi",
    )
    .replace(
        "#15=PLANE('',#5);",
        "#15=QUASI_UNIFORM_SURFACE('',1,1,((#300,#301),(#302,#303)),.PLANE_SURF.,.F.,.F.,.U.);",
    );
    let r = read_step("quasi.step", text).unwrap();
    let (a, v) = area_volume(&r);
    // the bottom's pcurve is a fit within the tolerance, not exact
    assert!((a - AREA).abs() <= 1e-6 * AREA, "area {a} vs {AREA}");
    assert!(
        (v - VOLUME).abs() <= 1e-6 * VOLUME,
        "volume {v} vs {VOLUME}"
    );
}

/// A quarter of a ball of radius 3 (the wedge between the half planes y = 0, x >= 0 and
/// x = 0, y >= 0): the sphere's face is bounded by two meridians through both poles,
/// and nothing in the file says which way round the sphere it goes but its orientation.
fn ball_wedge() -> String {
    "ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('wedge','2026-01-01T00:00:00',(''),(''),'hand','hand','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));
ENDSEC;
DATA;
#1=CARTESIAN_POINT('',(0.,0.,0.));
#2=DIRECTION('',(0.,0.,1.));
#3=DIRECTION('',(1.,0.,0.));
#4=DIRECTION('',(0.,-1.,0.));
#5=DIRECTION('',(0.,1.,0.));
#6=DIRECTION('',(-1.,0.,0.));
#7=DIRECTION('',(0.,0.,-1.));
#10=CARTESIAN_POINT('',(0.,0.,3.));
#11=CARTESIAN_POINT('',(0.,0.,-3.));
#12=VERTEX_POINT('north',#10);
#13=VERTEX_POINT('south',#11);
#20=AXIS2_PLACEMENT_3D('',#1,#4,#3);
#21=CIRCLE('',#20,3.);
#22=EDGE_CURVE('m0',#13,#12,#21,.T.);
#23=AXIS2_PLACEMENT_3D('',#1,#3,#5);
#24=CIRCLE('',#23,3.);
#25=EDGE_CURVE('m1',#13,#12,#24,.T.);
#26=VECTOR('',#7,1.);
#27=LINE('',#1,#26);
#28=EDGE_CURVE('axis',#12,#13,#27,.T.);
#30=PLANE('',#20);
#31=EDGE_LOOP('',(#32,#33));
#32=ORIENTED_EDGE('',*,*,#22,.T.);
#33=ORIENTED_EDGE('',*,*,#28,.T.);
#34=FACE_OUTER_BOUND('',#31,.T.);
#35=ADVANCED_FACE('y0',(#34),#30,.T.);
#40=AXIS2_PLACEMENT_3D('',#1,#6,#5);
#41=PLANE('',#40);
#42=EDGE_LOOP('',(#43,#44));
#43=ORIENTED_EDGE('',*,*,#28,.F.);
#44=ORIENTED_EDGE('',*,*,#25,.F.);
#45=FACE_OUTER_BOUND('',#42,.T.);
#46=ADVANCED_FACE('x0',(#45),#41,.T.);
#50=AXIS2_PLACEMENT_3D('',#1,#2,#3);
#51=SPHERICAL_SURFACE('',#50,3.);
#52=EDGE_LOOP('',(#53,#54));
#53=ORIENTED_EDGE('',*,*,#25,.T.);
#54=ORIENTED_EDGE('',*,*,#22,.F.);
#55=FACE_OUTER_BOUND('',#52,.T.);
#56=ADVANCED_FACE('ball',(#55),#51,.T.);
#60=CLOSED_SHELL('',(#35,#46,#56));
#61=MANIFOLD_SOLID_BREP('wedge',#60);
#62=ADVANCED_BREP_SHAPE_REPRESENTATION('',(#61),#70);
#70=(GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#71))
 GLOBAL_UNIT_ASSIGNED_CONTEXT((#72,#73)) REPRESENTATION_CONTEXT('',''));
#71=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#72,'distance_accuracy_value','');
#72=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.));
#73=(NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.));
ENDSEC;
END-ISO-10303-21;
"
    .to_string()
}

#[test]
fn a_face_between_two_meridians_goes_the_way_its_orientation_says() {
    // the sphere's face runs a quarter turn (counter-clockwise in its parameters), not
    // the three quarters the other way round nor more than a turn
    let r = read_step("wedge.step", ball_wedge()).unwrap();
    let (a, v) = area_volume(&r);
    let (ea, ev) = (2.0 * PI * 9.0, PI * 27.0 / 3.0);
    assert!((a - ea).abs() <= 1e-9 * ea, "area {a} vs {ea}");
    assert!((v - ev).abs() <= 1e-9 * ev, "volume {v} vs {ev}");
}

#[test]
fn a_face_bounded_by_b_spline_meridians_ending_at_the_poles_reads_with_them() {
    // the wedge above as CATIA writes it (tests/data/step/bspline_wedge.step, made by
    // hand): the meridians are B-spline curves (here exact rational half circles) ending
    // at the poles, one of them along the sphere's seam; the pcurves meet each pole at
    // the angle the curve comes in from
    let text = include_str!("../../data/step/bspline_wedge.step");
    let r = read_step("bspline_wedge.step", text).unwrap_or_else(|e| panic!("{e}"));
    let (a, v) = area_volume(&r);
    let (ea, ev) = (2.0 * PI * 9.0, PI * 27.0 / 3.0);
    // the pcurves are fitted within half the tolerance, the boundary is 3 pi long
    let tol = r.model.tolerance().get();
    assert!((a - ea).abs() <= 3.0 * PI * tol, "area {a} vs {ea}");
    assert!((v - ev).abs() <= 9.0 * 3.0 * PI * tol, "volume {v} vs {ev}");
}

#[test]
fn an_assembly_places_each_instance_once_whichever_way_its_relationships_point() {
    // two instances of the cylinder, the way SolidWorks writes them: the assembly is
    // rep_1 of each relationship (the product structure says so), the transformation's
    // first item a frame of the assembly's, the second the part's origin; the part's
    // product representation reaches its B-rep by a relationship without a
    // transformation; and a representation related to nothing holds the body again,
    // the way Pro/ENGINEER writes it
    let asm = "#300=PRODUCT_DEFINITION('asm','',#302,#303);
#301=PRODUCT_DEFINITION('part','',#302,#303);
#302=PRODUCT_DEFINITION_FORMATION('','',#304);
#303=PRODUCT_DEFINITION_CONTEXT('part definition',#305,'design');
#304=PRODUCT('p','p','',(#306));
#305=APPLICATION_CONTEXT('');
#306=PRODUCT_CONTEXT('',#305,'mechanical');
#310=PRODUCT_DEFINITION_SHAPE('','',#300);
#311=PRODUCT_DEFINITION_SHAPE('','',#301);
#320=SHAPE_DEFINITION_REPRESENTATION(#310,#330);
#321=SHAPE_DEFINITION_REPRESENTATION(#311,#331);
#330=SHAPE_REPRESENTATION('asm',(#350,#353),#40);
#331=SHAPE_REPRESENTATION('part',(#5),#40);
#341=SHAPE_REPRESENTATION_RELATIONSHIP('','',#331,#35);
#350=AXIS2_PLACEMENT_3D('',#354,#3,#4);
#352=AXIS2_PLACEMENT_3D('',#355,#4,#356);
#353=AXIS2_PLACEMENT_3D('',#1,#3,#4);
#354=CARTESIAN_POINT('',(100.,0.,0.));
#355=CARTESIAN_POINT('',(0.,50.,0.));
#356=DIRECTION('',(0.,1.,0.));
#360=NEXT_ASSEMBLY_USAGE_OCCURRENCE('1','','',#300,#301,$);
#361=NEXT_ASSEMBLY_USAGE_OCCURRENCE('2','','',#300,#301,$);
#362=PRODUCT_DEFINITION_SHAPE('','',#360);
#363=PRODUCT_DEFINITION_SHAPE('','',#361);
#370=(REPRESENTATION_RELATIONSHIP('','',#330,#331) REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#372) SHAPE_REPRESENTATION_RELATIONSHIP());
#371=(REPRESENTATION_RELATIONSHIP('','',#330,#331) REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#373) SHAPE_REPRESENTATION_RELATIONSHIP());
#372=ITEM_DEFINED_TRANSFORMATION('','',#350,#5);
#373=ITEM_DEFINED_TRANSFORMATION('','',#352,#5);
#380=CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#370,#362);
#381=CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#371,#363);
#390=SHAPE_REPRESENTATION('',(#34),#40);";
    let r = read_step("asm.step", cylinder(MM, asm, "asm")).unwrap();
    assert_eq!(r.solids.len(), 2);
    let (_, v) = area_volume(&r);
    assert!((v - 2.0 * VOLUME).abs() <= 1e-9 * VOLUME, "{v}");
    // one moved along x, one turned to lie along x at y = 50
    let faces: Vec<FaceId> = (0..r.model.counts().faces)
        .map(FaceId::from_index)
        .collect();
    let b = bbox::bounding_box(&r.model, &faces).unwrap();
    let (lo, hi) = ([0.0, -5.0, -5.0], [105.0, 55.0, 10.0]);
    for k in 0..3 {
        assert!(
            (b.min[k] - lo[k]).abs() <= 1e-9 && (b.max[k] - hi[k]).abs() <= 1e-9,
            "{:?}..{:?}",
            b.min,
            b.max
        );
    }
}

/// A sheet on the plane z = 0 between an arc of `conic` (from its point at `t = -1`,
/// `low`, to `t = 1`, `high`) and the chord joining the two.
fn conic_segment(conic: &str, low: [f64; 2], high: [f64; 2]) -> String {
    format!(
        "ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('conic','2026-01-01T00:00:00',(''),(''),'hand','hand','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));
ENDSEC;
DATA;
#1=CARTESIAN_POINT('',(0.,0.,0.));
#2=DIRECTION('',(0.,0.,1.));
#3=DIRECTION('',(1.,0.,0.));
#4=AXIS2_PLACEMENT_3D('',#1,#2,#3);
#5={conic};
#6=CARTESIAN_POINT('',({},{},0.));
#7=CARTESIAN_POINT('',({},{},0.));
#8=VERTEX_POINT('',#6);
#9=VERTEX_POINT('',#7);
#10=EDGE_CURVE('arc',#8,#9,#5,.T.);
#11=DIRECTION('',(0.,1.,0.));
#12=VECTOR('',#11,1.);
#13=LINE('',#6,#12);
#14=EDGE_CURVE('chord',#8,#9,#13,.T.);
#15=ORIENTED_EDGE('',*,*,#14,.T.);
#16=ORIENTED_EDGE('',*,*,#10,.F.);
#17=EDGE_LOOP('',(#15,#16));
#18=FACE_OUTER_BOUND('',#17,.T.);
#19=PLANE('',#4);
#20=ADVANCED_FACE('',(#18),#19,.T.);
#21=OPEN_SHELL('',(#20));
#22=SHELL_BASED_SURFACE_MODEL('',(#21));
#23=MANIFOLD_SURFACE_SHAPE_REPRESENTATION('',(#22),#30);
#30=(GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#31))
 GLOBAL_UNIT_ASSIGNED_CONTEXT((#32,#33)) REPRESENTATION_CONTEXT('',''));
#31=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#32,'distance_accuracy_value','');
#32=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.));
#33=(NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.));
ENDSEC;
END-ISO-10303-21;
",
        low[0], low[1], high[0], high[1]
    )
}

#[test]
fn a_fillet_band_bounded_as_occt_writes_it_is_the_band() {
    // the disc of make_filleted_disc.py: radius 10, height 4, both rims filleted with
    // radius 1.5. Its section (r, z) is the rectangle [0, 10] x [-2, 2] less two corners
    // (a square of side 1.5 less a quarter disc); area and volume by Pappus' theorems
    let text = include_str!("../../data/step/filleted_disc.step");
    let r = read_step("filleted_disc.step", text).unwrap_or_else(|e| panic!("{e}"));
    let (big, half, f) = (10.0f64, 2.0f64, 1.5f64);
    let c = big - f;
    // the profile's moment about the axis, the integral of r ds along it
    let arc = c * f * PI / 2.0 + f * f;
    let ea = 2.0 * PI * (2.0 * c * c / 2.0 + big * (2.0 * (half - f)) + 2.0 * arc);
    // the section's moment about the axis, the integral of r dA
    let corner = f * (big * big - c * c) / 2.0 - (PI * f * f / 4.0) * (c + 4.0 * f / (3.0 * PI));
    let ev = 2.0 * PI * (big * big / 2.0 * 2.0 * half - 2.0 * corner);
    let (a, v) = area_volume(&r);
    assert!((a - ea).abs() <= 1e-9 * ea, "area {a} vs {ea}");
    assert!((v - ev).abs() <= 1e-9 * ev, "volume {v} vs {ev}");
    assert!(
        r.repairs.iter().any(|x| x.what.contains("band")),
        "{:?}",
        r.repairs
    );
}

#[test]
fn edges_on_hyperbolas_and_parabolas_are_their_exact_arcs() {
    // the segment of x = 2 cosh t, y = sinh t cut off by its chord at t = +-1: area
    // ab (sinh(2T)/2 - T)
    let (c, s) = (1f64.cosh(), 1f64.sinh());
    let text = conic_segment("HYPERBOLA('',#4,2.,1.)", [2.0 * c, -s], [2.0 * c, s]);
    let r = read_step("hyperbola.step", text).unwrap();
    let a = mass::face_area(&r.model, FaceId::from_index(0)).unwrap();
    let exact = 2.0 * ((2f64).sinh() / 2.0 - 1.0);
    assert!((a - exact).abs() <= 1e-12 * exact, "{a} vs {exact}");
    // the parabola x = t^2, y = 2t (focal distance 1) cut at x = 1: area 8/3
    let text = conic_segment("PARABOLA('',#4,1.)", [1.0, -2.0], [1.0, 2.0]);
    let r = read_step("parabola.step", text).unwrap();
    let a = mass::face_area(&r.model, FaceId::from_index(0)).unwrap();
    assert!((a - 8.0 / 3.0).abs() <= 1e-12, "{a}");
}

#[test]
fn an_uncertainty_finer_than_f64_resolves_starts_at_the_finest_tolerance_that_holds() {
    // the file states 1e-17 mm, and its vertex is 3e-11 off the circle (rounding of the
    // writer's own, Parasolid-based, tolerance): read within 1e-12 of the model's size,
    // widened until it meets, and said
    let text = cylinder(MM, "", "fine")
        .replace("LENGTH_MEASURE(1.E-07)", "LENGTH_MEASURE(1.E-17)")
        .replace(
            "#9=CARTESIAN_POINT('',(5.,0.,0.));",
            "#9=CARTESIAN_POINT('',(5.00000000003,0.,0.));",
        );
    let r = read_step("fine.step", text).unwrap();
    assert_eq!(r.file_uncertainty, 1e-17);
    let t = r.model.tolerance().get();
    assert!(t > 3e-11 && t < 1e-9, "{t}");
    let (a, v) = area_volume(&r);
    assert!((a - AREA).abs() <= 1e-9 * AREA && (v - VOLUME).abs() <= 1e-9 * VOLUME);
}

#[test]
fn a_sphere_face_over_its_seam_and_through_both_poles_is_seven_eighths_of_it() {
    // OCCT's union of a box and a sphere on its corner (tests/data/step/
    // make_sphere_union_box.py): the loop's chains between the poles are shifted by
    // whole turns together; the closed forms (OCCT itself reads the file back wrong)
    let text = include_str!("../../data/step/sphere_union_box.step");
    let r = read_step("sphere_union_box.step", text).unwrap();
    let (a, v) = area_volume(&r);
    let ea = 600.0 - 27.0 * PI + 7.0 / 8.0 * 4.0 * PI * 36.0;
    let ev = 1000.0 + 7.0 / 8.0 * 4.0 / 3.0 * PI * 216.0;
    assert!((a - ea).abs() <= 1e-9 * ea, "area {a} vs {ea}");
    assert!((v - ev).abs() <= 1e-9 * ev, "volume {v} vs {ev}");
}

#[test]
fn an_edge_through_a_closed_b_splines_seam_is_one_curve_across_it() {
    // a disk of radius 2 bounded by a closed rational B-spline circle (start and end at
    // (2, 0, 0)) split at two vertices, (0, 2, 0) and (0, -2, 0): one edge runs from
    // the second back to the first through the curve's seam
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let text = format!(
        "ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('seam','2026-01-01T00:00:00',(''),(''),'hand','hand','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));
ENDSEC;
DATA;
#1=CARTESIAN_POINT('',(0.,0.,0.));
#2=DIRECTION('',(0.,0.,1.));
#3=DIRECTION('',(1.,0.,0.));
#4=AXIS2_PLACEMENT_3D('',#1,#2,#3);
#10=CARTESIAN_POINT('',(2.,0.,0.));
#11=CARTESIAN_POINT('',(2.,2.,0.));
#12=CARTESIAN_POINT('',(0.,2.,0.));
#13=CARTESIAN_POINT('',(-2.,2.,0.));
#14=CARTESIAN_POINT('',(-2.,0.,0.));
#15=CARTESIAN_POINT('',(-2.,-2.,0.));
#16=CARTESIAN_POINT('',(0.,-2.,0.));
#17=CARTESIAN_POINT('',(2.,-2.,0.));
#18=CARTESIAN_POINT('',(2.,0.,0.));
#20=(BOUNDED_CURVE() B_SPLINE_CURVE(2,(#10,#11,#12,#13,#14,#15,#16,#17,#18),.CIRCULAR_ARC.,.T.,.F.)
 B_SPLINE_CURVE_WITH_KNOTS((3,2,2,2,3),(0.,0.25,0.5,0.75,1.),.UNSPECIFIED.) CURVE()
 GEOMETRIC_REPRESENTATION_ITEM() RATIONAL_B_SPLINE_CURVE((1.,{h},1.,{h},1.,{h},1.,{h},1.))
 REPRESENTATION_ITEM(''));
#21=VERTEX_POINT('',#12);
#22=VERTEX_POINT('',#16);
#23=EDGE_CURVE('west',#21,#22,#20,.T.);
#24=EDGE_CURVE('east',#22,#21,#20,.T.);
#25=ORIENTED_EDGE('',*,*,#23,.T.);
#26=ORIENTED_EDGE('',*,*,#24,.T.);
#27=EDGE_LOOP('',(#25,#26));
#28=FACE_OUTER_BOUND('',#27,.T.);
#29=PLANE('',#4);
#30=ADVANCED_FACE('',(#28),#29,.T.);
#31=OPEN_SHELL('',(#30));
#32=SHELL_BASED_SURFACE_MODEL('',(#31));
#33=MANIFOLD_SURFACE_SHAPE_REPRESENTATION('',(#32),#40);
#40=(GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#41))
 GLOBAL_UNIT_ASSIGNED_CONTEXT((#42,#43)) REPRESENTATION_CONTEXT('',''));
#41=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#42,'distance_accuracy_value','');
#42=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.));
#43=(NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.));
ENDSEC;
END-ISO-10303-21;
"
    );
    let r = read_step("seam.step", &text).unwrap();
    let a = mass::face_area(&r.model, FaceId::from_index(0)).unwrap();
    assert!((a - 4.0 * PI).abs() <= 1e-12 * 4.0 * PI, "{a}");
    assert!(r
        .repairs
        .iter()
        .any(|x| x.what.contains("seam") && x.entities == [24]));
    // one closed edge from (0, 2, 0) round to itself
    let one = text
        .replace(
            "#23=EDGE_CURVE('west',#21,#22,#20,.T.);",
            "#23=EDGE_CURVE('all',#21,#21,#20,.T.);",
        )
        .replace("#27=EDGE_LOOP('',(#25,#26));", "#27=EDGE_LOOP('',(#25));");
    let r = read_step("closed.step", one).unwrap();
    let a = mass::face_area(&r.model, FaceId::from_index(0)).unwrap();
    assert!((a - 4.0 * PI).abs() <= 1e-12 * 4.0 * PI, "{a}");
}

#[test]
fn a_hole_wound_like_the_outer_loop_is_a_hole_all_the_same() {
    // a ring on z = 0 between circles of radius 5 and 2, both wound counter-clockwise
    // about the face's normal (and the hole listed first): the larger one, round the
    // other, is the outer loop
    let text = "ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('ring','2026-01-01T00:00:00',(''),(''),'hand','hand','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));
ENDSEC;
DATA;
#1=CARTESIAN_POINT('',(0.,0.,0.));
#2=DIRECTION('',(0.,0.,1.));
#3=DIRECTION('',(1.,0.,0.));
#4=AXIS2_PLACEMENT_3D('',#1,#2,#3);
#5=CIRCLE('',#4,5.);
#6=CIRCLE('',#4,2.);
#7=CARTESIAN_POINT('',(5.,0.,0.));
#8=CARTESIAN_POINT('',(2.,0.,0.));
#9=VERTEX_POINT('',#7);
#10=VERTEX_POINT('',#8);
#11=EDGE_CURVE('',#9,#9,#5,.T.);
#12=EDGE_CURVE('',#10,#10,#6,.T.);
#13=ORIENTED_EDGE('',*,*,#11,.T.);
#14=ORIENTED_EDGE('',*,*,#12,.T.);
#15=EDGE_LOOP('',(#13));
#16=EDGE_LOOP('',(#14));
#17=FACE_BOUND('',#16,.T.);
#18=FACE_BOUND('',#15,.T.);
#19=PLANE('',#4);
#20=ADVANCED_FACE('',(#17,#18),#19,.T.);
#21=OPEN_SHELL('',(#20));
#22=SHELL_BASED_SURFACE_MODEL('',(#21));
#23=MANIFOLD_SURFACE_SHAPE_REPRESENTATION('',(#22),#30);
#30=(GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#31))
 GLOBAL_UNIT_ASSIGNED_CONTEXT((#32,#33)) REPRESENTATION_CONTEXT('',''));
#31=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#32,'distance_accuracy_value','');
#32=(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.));
#33=(NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.));
ENDSEC;
END-ISO-10303-21;
";
    let r = read_step("ring.step", text).unwrap();
    let a = mass::face_area(&r.model, FaceId::from_index(0)).unwrap();
    assert!((a - 21.0 * PI).abs() <= 1e-12 * 21.0 * PI, "{a}");
    assert!(r
        .repairs
        .iter()
        .any(|x| x.what.contains("hole") && x.entities == [20]));
}

#[test]
fn a_closed_shell_of_two_bodies_that_share_no_edge_is_two_solids() {
    // the cylinder and a copy 20 along x (its entities renumbered from 501), all six
    // faces in one CLOSED_SHELL of one MANIFOLD_SOLID_BREP
    let one = cylinder(MM, "", "two");
    let body: Vec<&str> = one
        .lines()
        .filter(|l| {
            l.split('=')
                .next()
                .and_then(|id| id.trim_start_matches('#').parse::<u32>().ok())
                .is_some_and(|id| id <= 32)
        })
        .collect();
    let renumber = |l: &str| {
        let mut out = String::new();
        let mut rest = l;
        while let Some(k) = rest.find('#') {
            out.push_str(&rest[..k + 1]);
            rest = &rest[k + 1..];
            let digits = rest.chars().take_while(char::is_ascii_digit).count();
            let id: u32 = rest[..digits].parse().unwrap();
            out.push_str(&(id + 500).to_string());
            rest = &rest[digits..];
        }
        out.push_str(rest);
        if out.contains("CARTESIAN_POINT") {
            out.replace("(0.,0.,", "(20.,0.,")
                .replace("(5.,0.,", "(25.,0.,")
        } else {
            out
        }
    };
    let copy: String = body.iter().map(|l| renumber(l) + "\n").collect();
    let text = one.replace(
        "#33=CLOSED_SHELL('',(#24,#25,#32));",
        &format!("{copy}#33=CLOSED_SHELL('',(#24,#25,#32,#524,#525,#532));"),
    );
    let r = read_step("two.step", text).unwrap();
    assert_eq!(r.solids.len(), 2);
    let (a, v) = area_volume(&r);
    assert!((a - 2.0 * AREA).abs() <= 1e-9 * AREA && (v - 2.0 * VOLUME).abs() <= 1e-9 * VOLUME);
    assert!(r
        .repairs
        .iter()
        .any(|x| x.what.contains("share no edge") && x.entities == [34]));
}

#[test]
fn a_closed_shell_in_a_surface_model_stays_a_shell_and_is_reported() {
    let text = cylinder(MM, "", "sbsm").replace(
        "#34=MANIFOLD_SOLID_BREP('sbsm',#33);",
        "#34=SHELL_BASED_SURFACE_MODEL('sbsm',(#33));",
    );
    let r = read_step("sbsm.step", text).unwrap();
    assert_eq!((r.solids.len(), r.shells.len()), (0, 1));
    assert!(r
        .repairs
        .iter()
        .any(|x| x.what.contains("encloses a volume") && x.entities == [34]));
}

/// Every edge's tolerance, in id order.
fn edge_tolerances(m: &knotwork::topology::Model) -> Vec<f64> {
    (0..m.counts().edges)
        .map(|e| {
            m.edge(knotwork::topology::EdgeId::from_index(e))
                .unwrap()
                .tolerance
        })
        .collect()
}

#[test]
fn an_edge_off_its_face_gets_a_tolerance_of_its_own_and_the_model_keeps_the_files() {
    // the top plane 5e-7 above the circle that bounds it (five times the stated 1e-7):
    // that edge alone is widened, as the writer's kernel kept it; the file's tolerance
    // still holds everywhere else
    let text = cylinder(
        MM,
        "#200=CARTESIAN_POINT('',(0.,0.,10.0000005));
#201=AXIS2_PLACEMENT_3D('',#200,#3,#4);",
        "lifted",
    )
    .replace("#16=PLANE('',#6);", "#16=PLANE('',#201);");
    let r = read_step("lifted.step", text).unwrap();
    assert_eq!(r.model.tolerance().get(), 1e-7);
    let widened = r
        .repairs
        .iter()
        .find(|x| x.what == knotwork_io::step::repair_kinds::EDGE_TOLERANCE_WIDENED)
        .expect("the widening is reported");
    assert_eq!(
        (widened.count, widened.entities.as_slice()),
        (1, &[14u64][..])
    );
    let m = &r.model;
    let tolerances = edge_tolerances(m);
    let wide: Vec<f64> = tolerances.iter().copied().filter(|&t| t > 1e-7).collect();
    assert_eq!(wide.len(), 1, "{tolerances:?}");
    assert!(wide[0] >= 5e-7 && wide[0] <= 1e-6, "{}", wide[0]);
    // the disc keeps its radius; the volume gains at most the lift times the disc
    let (a, v) = area_volume(&r);
    assert!((a - AREA).abs() <= 1e-8 * AREA, "area {a} vs {AREA}");
    assert!(
        (v - VOLUME).abs() <= 25.0 * PI * 5e-7,
        "volume {v} vs {VOLUME}"
    );
    // the edge's tolerance survives the JSON model format
    let json = knotwork_io::json::model_to_json(m, r.units).unwrap();
    assert!(json.contains("\"tolerance\""));
    let (back, _) = knotwork_io::json::parse_model(&json, "lifted.json").unwrap();
    assert_eq!(edge_tolerances(&back), tolerances);
    assert_eq!(back.counts(), m.counts());
    // meshed finer than the edge's tolerance: the two faces along it are within the
    // tolerance plus the edge's (their points on it are that far off), the bottom within
    // the tolerance; closed
    let tol = 1e-6;
    let faces: Vec<FaceId> = (0..m.counts().faces).map(FaceId::from_index).collect();
    let mesh = tessellate::mesh_faces(m, &faces, &MeshOptions::new(tol, 0.5).unwrap()).unwrap();
    let rep = mesh.report(m).unwrap();
    assert!(rep.max_tolerance_ratio <= 1.0, "{rep:?}");
    assert_eq!((rep.edges_used_once, rep.edges_used_more), (0, 0));
    let mut meshed_to: Vec<f64> = mesh.groups.iter().map(|f| f.tolerance).collect();
    meshed_to.sort_by(f64::total_cmp);
    assert_eq!(meshed_to, vec![tol, tol + wide[0], tol + wide[0]]);
}
