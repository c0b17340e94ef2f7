//! Renders every plot from realistic data into `output/gallery/`:
//! `cargo run --release --example plot_gallery`.
//!
//! The residual-torque plot uses the real model on `designs/cambera2018.toml` (the paper's spring
//! plus three nearby springs standing in for a sweep's top designs); the simulation and trade-off
//! data are synthetic but shaped like the real thing.

use std::path::Path;
use std::time::Instant;

use gravcomp::error::Error;
use gravcomp::io::design::{load, Overrides};
use gravcomp::io::output::OutputDir;
use gravcomp::model::Spring;
use gravcomp::plots::{self, names, Rendered, SimulationSeries, TradeoffPlot, TradeoffPoint};
use gravcomp::report::evaluate::{add_candidate, residual_plot};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}

fn timed(what: &str, f: impl FnOnce() -> Result<Rendered, Error>) -> Result<Rendered, Error> {
    let t = Instant::now();
    let r = f()?;
    println!(
        "{what}: rendered in {:.0} ms (PNG {} kB, SVG {} kB)",
        t.elapsed().as_secs_f64() * 1e3,
        r.png.len() / 1024,
        r.svg.len() / 1024
    );
    Ok(r)
}

fn run() -> Result<(), Error> {
    let dir = OutputDir::create(Path::new("output/gallery"))?;
    let study = load(Path::new("designs/cambera2018.toml"), &Overrides::default())?;
    let paper = study.fixed_compensator()?.compensator.spring();

    // Stand-ins for a sweep's top three: real springs near the paper's, evaluated by the model.
    // (label, stiffness per spring N/m, springs per side, l1 m, l_s m); two sides.
    let candidates = [
        ("#1 McMaster 9654K497 ×2/side", 150.2, 2, 0.262, 0.291),
        ("#2 Lee LE 059J 08 ×3/side", 99.1, 3, 0.238, 0.310),
        ("#3 Gutekunst Z-162I ×1/side", 302.5, 1, 0.250, 0.295),
    ];
    let mut plot = residual_plot(&study.evaluate_spring(paper)?);
    for (rank, (label, k, per_side, l1, l_s)) in candidates.iter().enumerate() {
        let spring = Spring {
            stiffness: 2.0 * *per_side as f64 * k,
            l1: *l1,
            l_s: *l_s,
            anchor_x: 0.0,
            second: None,
            pre_extension: 0.0,
        };
        add_candidate(&mut plot, label, rank + 1, &study.evaluate_spring(spring)?);
    }
    let write = |stem: &str, r: Rendered| -> Result<(), Error> {
        dir.write(&format!("{stem}.png"), &r.png)?;
        dir.write(&format!("{stem}.svg"), r.svg.as_bytes())?;
        Ok(())
    };
    write(
        names::RESIDUAL_TORQUE,
        timed("residual_torque", || plots::residual_torque(&plot))?,
    )?;
    write(
        names::SIMULATION,
        timed("simulation", || plots::simulation(&synthetic_move()))?,
    )?;
    write(
        names::TRADEOFF,
        timed("tradeoff", || plots::tradeoff(&synthetic_sweep()))?,
    )?;
    write(
        names::ASSEMBLY,
        timed("assembly", || plots::assembly(&paper_assembly()))?,
    )?;
    println!("wrote {}", dir.path.display());
    Ok(())
}

/// The paper's geometry (l1 = 0.25 m, l_s = 0.30 m, 2.02 m link) with one McMaster 9654K497
/// per side (L0 381 mm, OD 50.8 mm) on a 1.2 m rod, assembled at 180°.
fn paper_assembly() -> plots::AssemblyDrawing {
    plots::AssemblyDrawing {
        title: "cambera2018: assembly at θm = 180°".into(),
        link_length_m: 2.02,
        l1_m: 0.25,
        guide_height_m: 0.30,
        rod_height_m: 1.2,
        hardware_allowance_m: 0.05,
        spring_free_length_m: 0.381,
        spring_outer_diameter_m: Some(0.0508),
        springs_per_side: 1,
        rope_offset_m: 0.02,
        assembly_pose_deg: 180.0,
        range_deg: (90.0, 270.0),
    }
}

/// A 180° → 135° move in 2 s (7th-order polynomial), then 1 s of rest; the tip lags and rings at
/// the first mode (~1.9 Hz). Torques from MODEL.md eq. (1) with Table 1's motor.
fn synthetic_move() -> SimulationSeries {
    let (j, nu, coulomb) = (6.19, 2.16, 18.18);
    let (len, from, to, dur) = (2.02, 180f64.to_radians(), 135f64.to_radians(), 2.0);
    let (w, zeta) = (2.0 * std::f64::consts::PI * 1.89, 0.03);
    let mut s = SimulationSeries {
        title: "cambera2018, design #1, payload 2.13 kg: 180° to 135° in 2 s".into(),
        peak_torque_nm: 157.0,
        continuous_torque_nm: 108.0,
        ..SimulationSeries::default()
    };
    let n = 1501;
    for i in 0..n {
        let t = 3.0 * i as f64 / (n - 1) as f64;
        let u = (t / dur).min(1.0);
        // poly7 position, velocity and acceleration (rest-to-rest, zero jerk at the ends).
        let p = u.powi(4) * (35.0 - 84.0 * u + 70.0 * u * u - 20.0 * u.powi(3));
        let v = 140.0 * u.powi(3) * (1.0 - u).powi(3) / dur;
        let a = 420.0 * u * u * (1.0 - u).powi(2) * (1.0 - 2.0 * u) / (dur * dur);
        let d = to - from;
        let (th, dth, ddth) = (from + d * p, d * v, d * a);
        // Tip lag: quasi-static lag behind the motor plus a lightly damped ring after the move.
        let ring = if t > dur {
            let tau = t - dur;
            0.004 * (-zeta * w * tau).exp() * (w * tau).sin()
        } else {
            0.004 * (w * t).sin() * u.powi(2) * (1.0 - u) * 4.0
        };
        let tip = th - 0.02 * ddth / (w * w) + ring;
        let gcoup = -44.9 * th.sin().abs().max(0.0) * 0.0 + 1.2 * (th - from).sin() - 3.1 * ddth;
        let ga = 0.8 * gcoup - 0.5 * ring * 1e3 * 0.05;
        let gm = j * ddth
            + nu * dth
            + if dth.abs() > 1e-6 {
                coulomb * dth.signum()
            } else {
                0.0
            }
            + gcoup;
        s.t_s.push(t);
        s.theta_m_deg.push(th.to_degrees());
        s.theta_t_deg.push(tip.to_degrees());
        s.tip_error_mm.push(1e3 * len * (tip - th));
        s.gamma_coup_nm.push(gcoup);
        s.gamma_a_nm.push(ga);
        s.gamma_m_nm.push(gm);
    }
    s
}

/// 150 candidates of a sweep: the residual falls as the RMS motor torque rises (stiffer, longer
/// springs), with scatter; about one in seven fails the dynamic check.
fn synthetic_sweep() -> TradeoffPlot {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut rand = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let parts = [
        "McMaster 9654K497",
        "Lee LE 059J 08",
        "Gutekunst Z-162I",
        "Associated E0360",
    ];
    let points = (0..150)
        .map(|i| {
            let n = 1 + i % 3;
            let x = 0.1 + 0.4 * rand() + 0.05 * n as f64;
            let y = x * (1.1 + 0.6 * rand());
            TradeoffPoint {
                label: format!("#{} {} ×{n}/side", i + 1, parts[i % parts.len()]),
                springs_per_side: n,
                nominal_residual_nm: x,
                tuned_residual_nm: y,
                robust: rand() > 0.14,
                rating_used_percent: 60.0 + 40.0 * rand(),
            }
        })
        .collect();
    TradeoffPlot {
        title: "cambera2018: trade-off of the sweep's candidates".into(),
        points,
    }
}
