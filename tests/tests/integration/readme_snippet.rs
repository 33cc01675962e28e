//! The library snippet of the README, kept compiling and true.

use knotwork::geometry::{circle, Frame};
use knotwork::math::DVec3;

#[test]
fn readme_library_snippet() -> knotwork::Result<()> {
    let c = circle(&Frame::WORLD, 2.0)?; // exact rational quadratic
    let p = c.point(0.3)?; // |p| == 2 to 1e-14
    assert!((p.length() - 2.0).abs() <= 2e-14);
    let c2 = c.elevate_degree(1)?.refine_knots(&[0.1, 0.7])?; // same curve, more control
    assert!(knotwork_tests::curve_deviation(&c, &c2, 1000) <= 1e-14);
    let foot = c.closest_point(DVec3::new(3.0, 3.0, 1.0))?; // (√2, √2, 0)
    assert!((foot.point - DVec3::new(2f64.sqrt(), 2f64.sqrt(), 0.0)).length() <= 1e-12);

    use knotwork::construct::{revolve, Axis};
    let tube = circle(
        &Frame::new(DVec3::new(10.0, 0.0, 0.0), DVec3::Y, DVec3::X)?,
        3.0,
    )?;
    let torus = revolve(
        &tube,
        &Axis::new(DVec3::ZERO, DVec3::Z)?,
        std::f64::consts::TAU,
    )?;
    let area = torus.area()?; // 4 pi^2 R r to 1e-12
    let exact = 4.0 * std::f64::consts::PI.powi(2) * 30.0;
    assert!((area - exact).abs() <= 1e-12 * exact);
    Ok(())
}
