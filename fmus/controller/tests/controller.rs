//! Controller against closed forms: torque law, filter, PI loop, limits, anti-windup.

use approx::assert_relative_eq;
use companion_controller::{Controller, ControllerParams, Region, Tuning, TurbineData};

fn default_params() -> (TurbineData, Tuning, ControllerParams) {
    let data = TurbineData::default();
    let tuning = Tuning::compute(&data);
    let params = ControllerParams::from_tuning(&data, &tuning);
    (data, tuning, params)
}

#[test]
fn k_opt_puts_the_rotor_at_the_optimal_tip_speed_ratio() {
    // In region 2 the generator torque k ω_g² balances the aerodynamic torque at λ_opt.
    let (data, tuning, _) = default_params();
    let n = data.gearbox_ratio;
    for v in [6.0, 8.0] {
        let w_r = companion_rotor::cp::LAMBDA_OPT * v / data.rotor.radius;
        let t_aero = data.rotor.aero_torque(v, w_r, 0.0);
        let t_gen = tuning.k_opt * (n * w_r).powi(2);
        // CP_MAX and LAMBDA_OPT are the surface's optimum rounded to 4 digits.
        assert_relative_eq!(t_aero, n * t_gen, max_relative = 5e-4);
    }
}

#[test]
fn torque_law_is_continuous_and_k_omega_squared_in_region_two() {
    let (_, tuning, p) = default_params();
    let mut last = p.torque_law(0.0, 0.0).0;
    let dw = 1e-4;
    let max_slope = p.rated_power / p.rated_speed / (p.rated_speed - p.sync_speed());
    let mut seen = Vec::new();
    let mut w = dw;
    while w < 1.3 * p.rated_speed {
        let (t, region) = p.torque_law(w, 0.0);
        assert!(
            (t - last).abs() <= 1.01 * max_slope * dw + 1e-9,
            "jump at ω = {w}: {last} → {t}"
        );
        if region == Region::Two {
            assert_relative_eq!(t, tuning.k_opt * w * w, max_relative = 1e-12);
        }
        if !seen.contains(&region) {
            seen.push(region);
        }
        last = t;
        w += dw;
    }
    assert_eq!(
        seen,
        vec![
            Region::One,
            Region::OneHalf,
            Region::Two,
            Region::TwoHalf,
            Region::Three
        ]
    );
    // Rated torque at rated speed from both sides; constant power above.
    let rated_torque = p.rated_power / p.rated_speed;
    assert_relative_eq!(
        p.torque_law(p.rated_speed * (1.0 - 1e-12), 0.0).0,
        rated_torque,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        p.torque_law(1.1 * p.rated_speed, 0.0).0 * 1.1 * p.rated_speed,
        p.rated_power,
        max_relative = 1e-12
    );
    // Pitch above θ_min + 1° selects region 3.
    assert_eq!(
        p.torque_law(0.95 * p.rated_speed, 2f64.to_radians()).1,
        Region::Three
    );
    // The transition speed lies on both curves.
    let wt = p.transition_speed();
    let s = rated_torque / (p.rated_speed - p.sync_speed());
    assert_relative_eq!(
        tuning.k_opt * wt * wt,
        s * (wt - p.sync_speed()),
        max_relative = 1e-9
    );
}

#[test]
fn filter_step_response_matches_the_closed_form() {
    let (_, _, p) = default_params();
    for dt in [0.001, 0.01, 0.05] {
        let mut c = Controller::new(ControllerParams {
            speed_start: 0.0,
            ..p.clone()
        })
        .unwrap();
        let n = (10.0 / dt) as usize;
        for i in 1..=n {
            let out = c.step(dt, 100.0);
            let t = i as f64 * dt;
            let expected = 100.0 * (1.0 - (-2.0 * std::f64::consts::PI * 0.25 * t).exp());
            assert!(
                (out.filtered_speed - expected).abs() < 1e-9,
                "dt {dt} t {t}"
            );
        }
    }
}

/// Linearised rotor in region 3 (Jonkman et al. 2009, §7.3): the pitch changes the
/// aerodynamic torque by (∂P/∂θ)/Ω0 per radian; constant generator power and aero
/// damping neglected, as in the design:  I Δω̇_r = (∂P/∂θ)(θ)/Ω0 · Δθ.
fn closed_loop_response(
    p: &ControllerParams,
    data: &TurbineData,
    sens: &dyn Fn(f64) -> f64,
    theta0: f64,
    dw0: f64,
    dt: f64,
    t_end: f64,
) -> Vec<(f64, f64)> {
    let n = data.gearbox_ratio;
    let i_dt = data.drivetrain_inertia();
    let omega0 = data.rated_rotor_speed();
    let mut c = Controller::new(ControllerParams {
        pitch_start: theta0,
        speed_start: p.rated_speed,
        filter_corner: 100.0,
        pitch_rate_max: 1.0,
        ..p.clone()
    })
    .unwrap();
    let mut dw = dw0; // rotor speed deviation [rad/s]
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < t_end {
        let theta = c.step(dt, p.rated_speed + n * dw).pitch;
        // Explicit Euler on the rotor speed, the pitch held over the step.
        dw += dt * sens(theta0) / omega0 * (theta - theta0) / i_dt;
        t += dt;
        out.push((t, dw));
    }
    out
}

#[test]
fn pitch_loop_on_a_linearised_rotor_has_the_design_poles() {
    let (data, tuning, p) = default_params();
    // Plant sensitivity = the tuning's fitted line: the closed loop must be the design
    // second-order system  s² + 2ζω_n s + ω_n² with the speed error starting at Δω0, 0.
    // At θ0 > 0 the baseline's form θ = GK(θ)(K_P e + K_I ∫e) changes the local loop gain
    // by g = (θ_K + θ0)/(θ_K + 2θ0) (the schedule also scales the integral's held
    // value), so ω_n → ω_n √g and ζ → ζ √g; at θ0 → 0 the design poles are exact.
    for theta0 in [0.002, 0.02, 0.1, 0.2] {
        let sens = |th: f64| tuning.dp_dtheta_0 * (1.0 + th / tuning.theta_k);
        let dw0 = 1e-4;
        let resp = closed_loop_response(&p, &data, &sens, theta0, dw0, 1e-3, 15.0);
        let g = (tuning.theta_k + theta0) / (tuning.theta_k + 2.0 * theta0);
        let (z, wn) = (0.7 * g.sqrt(), 0.6 * g.sqrt());
        let wd = wn * (1.0 - z * z).sqrt();
        // Δω(t) = Δω0 e^{−ζω_n t}(cos ω_d t − ζω_n/ω_d sin ω_d t)  (Δω̇(0) = −2ζω_n Δω0 from K_P)
        let mut max_err: f64 = 0.0;
        for &(t, dw) in &resp {
            let expected =
                dw0 * (-z * wn * t).exp() * ((wd * t).cos() - z * wn / wd * (wd * t).sin());
            max_err = max_err.max((dw - expected).abs());
        }
        assert!(max_err < 0.005 * dw0, "θ0 = {theta0}: max error {max_err}");
    }
}

#[test]
fn closed_loop_poles_with_the_real_cp_surface_sensitivity() {
    // With the sensitivity of the Cp surface itself at each region-3 point (not the
    // fitted line), the characteristic polynomial I Ω0 s² + N(−∂P/∂θ) GK (K_P s + K_I)
    // keeps ζ and ω_n within 10 % of the design.
    let (data, tuning, p) = default_params();
    let i_dt = data.drivetrain_inertia();
    let omega0 = data.rated_rotor_speed();
    for &(v, theta, sens) in &tuning.points {
        let gk = p.gain_correction(theta);
        let a1 = data.gearbox_ratio * (-sens) * gk * p.kp / (i_dt * omega0);
        let a0 = data.gearbox_ratio * (-sens) * gk * p.ki / (i_dt * omega0);
        let wn = a0.sqrt();
        let zeta = a1 / (2.0 * wn);
        assert!((wn / 0.6 - 1.0).abs() < 0.1, "v = {v}: ω_n = {wn}");
        assert!((zeta / 0.7 - 1.0).abs() < 0.1, "v = {v}: ζ = {zeta}");
    }
}

#[test]
fn pitch_loop_damping_with_the_terms_the_design_neglects() {
    // The design (Jonkman et al. 2009, §7.4) neglects the aerodynamic damping
    // ∂T_aero/∂Ω and the constant-power generator torque's −∂T_gen/∂Ω = P/Ω0². On this
    // Cp surface both feed the rotor speed back positively in most of region 3
    // (∂T_aero/∂Ω > 0 on the stall side of the fit above about 14 m/s):
    // I Ω0 s² + (N(−∂P/∂θ) GK K_P − D Ω0) s + N(−∂P/∂θ) GK K_I = 0,
    // D = ∂T_aero/∂Ω + P/Ω0². The loop stays stable, its damping falling with the wind
    // from near the design's 0.7 to about a third of it at cut-out
    // (docs/DRIVETRAIN.md, "Controller").
    let (data, tuning, p) = default_params();
    let i_dt = data.drivetrain_inertia();
    let omega0 = data.rated_rotor_speed();
    let mut zetas = Vec::new();
    for &(v, theta, sens) in &tuning.points {
        let h = 1e-6 * omega0;
        let dt_dw = (data.rotor.aero_torque(v, omega0 + h, theta)
            - data.rotor.aero_torque(v, omega0 - h, theta))
            / (2.0 * h);
        let d = dt_dw + data.rated_mechanical_power / (omega0 * omega0);
        let gk = p.gain_correction(theta);
        let a1 = data.gearbox_ratio * (-sens) * gk * p.kp / (i_dt * omega0) - d / i_dt;
        let a0 = data.gearbox_ratio * (-sens) * gk * p.ki / (i_dt * omega0);
        let zeta = a1 / (2.0 * a0.sqrt());
        println!(
            "v = {v:5.2} m/s, pitch {:6.3}°: ∂T_aero/∂Ω = {dt_dw:10.4e} N·m·s/rad, ζ = {zeta:.3}",
            theta.to_degrees()
        );
        zetas.push((v, dt_dw, zeta));
    }
    // Just above rated the rotor damps itself (∂T_aero/∂Ω < 0) and ζ is within 15 % of
    // the design; at 25 m/s ζ is the lowest and still positive.
    let (v_first, dt_first, z_first) = zetas[0];
    assert!(
        dt_first < 0.0 && (z_first / 0.7 - 1.0).abs() < 0.15,
        "v = {v_first}: ζ = {z_first}"
    );
    let (v_last, dt_last, z_last) = *zetas.last().unwrap();
    assert!(
        dt_last > 0.0 && (0.15..0.35).contains(&z_last),
        "v = {v_last}: ζ = {z_last}"
    );
    assert!(zetas.iter().all(|&(_, _, z)| z >= z_last && z > 0.0));
}

#[test]
fn pitch_rate_and_angle_limits_are_honoured() {
    let (_, _, p) = default_params();
    let mut c = Controller::new(ControllerParams {
        speed_start: 1.5 * p.rated_speed,
        ..p.clone()
    })
    .unwrap();
    let dt = 0.01;
    let mut last = 0.0;
    let mut reached_max = false;
    for _ in 0..2000 {
        let out = c.step(dt, 1.5 * p.rated_speed);
        assert!(out.pitch - last <= p.pitch_rate_max * dt + 1e-12);
        assert!(out.pitch <= p.pitch_max + 1e-15 && out.pitch >= p.pitch_min);
        reached_max |= out.pitch == p.pitch_max;
        last = out.pitch;
    }
    assert!(reached_max);
    // The first seconds move at exactly the rate limit (large error).
    let mut c = Controller::new(ControllerParams {
        speed_start: 1.5 * p.rated_speed,
        ..p.clone()
    })
    .unwrap();
    for i in 1..=100 {
        let out = c.step(dt, 1.5 * p.rated_speed);
        assert_relative_eq!(
            out.pitch,
            p.pitch_rate_max * dt * f64::from(i),
            max_relative = 1e-9
        );
    }
    // Down to the minimum, never below.
    let mut last = c.outputs().pitch;
    for _ in 0..3000 {
        let out = c.step(dt, 0.9 * p.rated_speed);
        assert!(out.pitch >= p.pitch_min);
        assert!(last - out.pitch <= p.pitch_rate_max * dt + 1e-12);
        last = out.pitch;
    }
    assert_eq!(c.outputs().pitch, p.pitch_min);
}

#[test]
fn anti_windup_keeps_the_integrator_within_the_pitch_limits() {
    let (_, _, p) = default_params();
    let dt = 0.01;
    // Long below-rated operation: the integrator stays at θ_min/(GK K_I) = 0 …
    let mut c = Controller::new(ControllerParams {
        speed_start: 0.9 * p.rated_speed,
        ..p.clone()
    })
    .unwrap();
    for _ in 0..10_000 {
        c.step(dt, 0.9 * p.rated_speed);
    }
    assert_eq!(c.integral(), 0.0);
    assert_eq!(c.outputs().pitch, 0.0);
    // … so that an overspeed pitches in the first step in which the filtered speed
    // exceeds rated: P + I from a zero integral (a wound-up integrator, −0.1 ω_rated ×
    // 100 s, would hold the pitch at 0 for minutes).
    let mut c2 = c.clone();
    let out = loop {
        let out = c2.step(dt, 1.2 * p.rated_speed);
        if out.filtered_speed > p.rated_speed {
            break out;
        }
        assert_eq!(out.pitch, 0.0);
    };
    let err = out.filtered_speed - p.rated_speed;
    let expected = p.gain_correction(0.0) * (p.kp * err + p.ki * err * dt);
    assert!(out.pitch > 0.0);
    assert_relative_eq!(
        out.pitch,
        expected.min(p.pitch_rate_max * dt),
        max_relative = 1e-9
    );
    // Long overspeed: the integrator saturates at θ_max/(GK K_I) and, when the speed
    // falls below rated again, the pitch leaves θ_max within one step.
    let mut c = Controller::new(ControllerParams {
        speed_start: 1.5 * p.rated_speed,
        ..p.clone()
    })
    .unwrap();
    for _ in 0..20_000 {
        c.step(dt, 1.5 * p.rated_speed);
    }
    assert_eq!(c.outputs().pitch, p.pitch_max);
    let gk = p.gain_correction(p.pitch_max);
    assert_relative_eq!(
        c.integral(),
        p.pitch_max / (gk * p.ki),
        max_relative = 1e-12
    );
    let mut below = c.clone();
    let mut pitch_fell = false;
    for _ in 0..300 {
        let out = below.step(dt, 0.5 * p.rated_speed);
        pitch_fell |= out.pitch < p.pitch_max;
        if pitch_fell {
            break;
        }
    }
    assert!(
        pitch_fell,
        "the pitch must leave θ_max within the filter's lag, not after an unwinding"
    );
}

#[test]
fn an_integral_gain_near_the_smallest_double_keeps_the_commands_finite() {
    let (_, _, p) = default_params();
    // ki within its range [0, 100] whose product with GK underflows to 0 once the
    // pitch passes theta_k (the anti-windup bounds would be 0/0, which `clamp` refuses
    // with a panic), and a start pitch its integral cannot hold in doubles.
    for pitch_start in [0.0, 0.3] {
        let params = ControllerParams {
            ki: f64::from_bits(1), // 4.9e-324
            theta_k: 1e-3,
            pitch_min: 0.0,
            pitch_start,
            speed_start: 1.5 * p.rated_speed,
            ..p.clone()
        };
        let mut c = Controller::new(params.clone()).expect("valid parameters");
        assert!(c.integral().is_finite());
        for _ in 0..2_000 {
            let out = c.step(0.01, 1.5 * p.rated_speed);
            assert!(out.pitch.is_finite() && out.torque.is_finite());
            assert!((params.pitch_min..=params.pitch_max).contains(&out.pitch));
        }
        // Overspeed pitches, by the proportional term.
        assert!(c.outputs().pitch > 0.01);
    }
}

#[test]
fn torque_rate_limit_is_honoured() {
    let (_, _, p) = default_params();
    let mut c = Controller::new(ControllerParams {
        speed_start: 0.3 * p.rated_speed,
        ..p.clone()
    })
    .unwrap();
    let dt = 0.01;
    let mut last = c.outputs().torque;
    for _ in 0..1000 {
        let out = c.step(dt, p.rated_speed);
        assert!(out.torque - last <= p.max_torque_rate * dt * (1.0 + 1e-12));
        assert!(out.torque <= p.max_torque);
        last = out.torque;
    }
}

#[test]
fn bad_parameters_are_refused() {
    let (_, _, p) = default_params();
    let err = Controller::new(ControllerParams {
        filter_corner: 0.0,
        ..p.clone()
    })
    .unwrap_err();
    assert_eq!(err.name, "filter_corner");
    assert_eq!(err.value, 0.0);
    assert!(Controller::new(ControllerParams {
        region2_speed: 0.5 * p.cut_in_speed,
        ..p.clone()
    })
    .is_err());
    // In its range, but with a gain correction that changes sign over the schedule:
    // the message says which condition fails.
    let err = Controller::new(ControllerParams {
        theta_k: -0.5,
        pitch_schedule_max: 0.6,
        ..p
    })
    .unwrap_err();
    assert_eq!(err.name, "theta_k");
    assert!(
        err.to_string().starts_with(
            "parameter theta_k = -0.5 is refused: |theta_k| must be at least 0.001 and 1 + \
             pitch_schedule_max / theta_k above 0.1"
        ),
        "{err}"
    );
}

#[test]
fn the_torque_law_is_continuous_for_every_accepted_k_opt_and_region2_speed() {
    // k_opt up to T_rated/ω_rated² (the region-2 curve meets the region-2½ line below
    // rated speed) and region 2 beginning below that crossing are accepted, and the
    // torque law is then continuous from cut-in to rated speed; beyond either bound
    // (k_opt = 0.3 made region 2 run at the maximum torque below rated and jump 10 %
    // at rated; region2_speed above ω_t jumped from region 1½ into 2½) it is refused.
    let (_, _, p) = default_params();
    let rated_torque = p.rated_power / p.rated_speed;
    let k_limit = rated_torque / p.rated_speed.powi(2);
    for k_opt in [0.5 * k_limit, 0.999 * k_limit] {
        let q = ControllerParams { k_opt, ..p.clone() };
        let region2_speed = q.region2_speed.min(0.99 * q.transition_speed());
        let q = ControllerParams { region2_speed, ..q };
        Controller::new(q.clone()).expect("accepted");
        let n = 100_000;
        let dw = (q.rated_speed - q.cut_in_speed) / f64::from(n);
        // The steepest branch, the 2½ line, moves by its slope times Δω per step.
        let slope = rated_torque / (q.rated_speed - q.sync_speed());
        let mut last = q.torque_law(q.cut_in_speed, 0.0).0;
        for i in 1..n {
            let w = q.cut_in_speed + f64::from(i) * dw;
            let t = q.torque_law(w, 0.0).0;
            assert!(
                (t - last).abs() <= 1.0001 * slope * dw,
                "k_opt {k_opt}: jump at {w}"
            );
            last = t;
        }
    }
    let err = Controller::new(ControllerParams {
        k_opt: 1.001 * k_limit,
        ..p.clone()
    })
    .unwrap_err();
    assert_eq!((err.name, err.max), ("k_opt", k_limit));
    let err = Controller::new(ControllerParams {
        region2_speed: 1.001 * p.transition_speed(),
        ..p.clone()
    })
    .unwrap_err();
    assert_eq!((err.name, err.max), ("region2_speed", p.transition_speed()));
    let err = Controller::new(ControllerParams {
        pitch_min: -0.05,
        ..p
    })
    .unwrap_err();
    assert_eq!((err.name, err.min), ("pitch_min", 0.0));
}

#[test]
fn a_restored_state_repeats_the_same_commands() {
    let (_, _, p) = default_params();
    let mut c = Controller::new(p.clone()).unwrap();
    for i in 0..500 {
        c.step(
            0.01,
            p.rated_speed * (1.0 + 0.05 * (f64::from(i) * 0.03).sin()),
        );
    }
    let saved = c.state();
    let run = |c: &mut Controller| {
        (0..300)
            .map(|i| c.step(0.01, p.rated_speed * (1.02 + 0.01 * f64::from(i % 7))))
            .collect::<Vec<_>>()
    };
    let first = run(&mut c);
    let mut other = Controller::new(p.clone()).unwrap();
    other.set_state(saved);
    assert_eq!(run(&mut other), first);
}
