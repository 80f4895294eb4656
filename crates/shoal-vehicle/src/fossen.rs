//! The 3-DOF horizontal-plane model in Fossen's form, `M nu_r' + C(nu_r) nu_r + D(nu_r) nu_r =
//! tau`, with the ocean current entering through the relative velocity `nu_r = nu - nu_c`, and
//! its REMUS 100 preset.
//!
//! The equations, term by term, and the source of every coefficient are in `docs/vehicle.md`.

use std::f64::consts::PI;

use shoal_geom::{DVec2, wrap_angle};

use crate::actuator::{ActuatorLimits, rk4_lanes};
use crate::error::{ParamError, finite, in_range, non_negative, positive};
use crate::state::sanitize_current;
use crate::state::{ActuatorCommand, ActuatorState, BodyVelocity, Hull, TimeStep, VehicleState};
use crate::vehicle::{Vehicle, substeps};

/// Parameters of the 3-DOF model. A plain struct: build one by hand or start from
/// [`Fossen3DofParams::remus100`] and change fields; [`Fossen3DofParams::validate`] (called by
/// [`Fossen3Dof::new`]) rejects non-physical values.
///
/// Frame: x forward, y to port, yaw counter-clockwise (the workspace's frame). The model is
/// mirror-symmetric, so Fossen's NED equations hold unchanged with positive rudder turning the
/// bow to port.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fossen3DofParams {
    /// Overall length L, m. REMUS 100: 1.6.
    pub length: f64,
    /// Hull diameter D (the beam), m. REMUS 100: 0.19.
    pub diameter: f64,
    /// Water density rho, kg/m^3. Typical: 1026.
    pub rho: f64,
    /// Rigid-body mass m, kg. REMUS 100: 31.0 (spheroid of L and D, neutrally buoyant).
    pub mass: f64,
    /// Rigid-body yaw moment of inertia I_z about the origin, kg m^2. REMUS 100: 4.03.
    pub inertia_z: f64,
    /// Surge added mass -X_udot, kg (>= 0). REMUS 100: 0.84.
    pub added_mass_surge: f64,
    /// Sway added mass -Y_vdot, kg (>= 0). REMUS 100: 29.4.
    pub added_mass_sway: f64,
    /// Yaw added inertia -N_rdot, kg m^2 (>= 0). REMUS 100: 3.43.
    pub added_inertia_yaw: f64,
    /// Low-speed linear surge damping -X_u at zero relative speed, N s/m (>= 0).
    /// REMUS 100: (m - X_udot) / T1 with T1 = 20 s, 1.59.
    pub linear_damping_surge: f64,
    /// Low-speed linear sway damping -Y_v at zero relative speed, N s/m (>= 0).
    /// REMUS 100: (m - Y_vdot) / T2 with T2 = 20 s, 3.02.
    pub linear_damping_sway: f64,
    /// Linear yaw damping -N_r, N m s/rad (>= 0). REMUS 100: (I_z - N_rdot) / T6, T6 = 1 s: 7.45.
    pub linear_damping_yaw: f64,
    /// The surge and sway linear damping are scaled by `exp(-decay * U_r)`, so that quadratic
    /// drag and cross-flow dominate at speed; s/m (>= 0). REMUS 100: 3.
    pub linear_damping_decay: f64,
    /// Axial drag coefficient C_d on the frontal area pi D^2 / 4 (>= 0). REMUS 100: 0.42.
    pub drag_coefficient: f64,
    /// 2-D cross-flow drag coefficient (Hoerner's curve at B/2T = 0.5) (>= 0). REMUS 100: 1.198.
    pub crossflow_drag_coefficient: f64,
    /// Rudder (tail fin pair) area A_r, m^2. REMUS 100: 0.0133.
    pub rudder_area: f64,
    /// Rudder lift coefficient C_L,delta, per rad (>= 0). REMUS 100: 0.5.
    pub rudder_lift_coefficient: f64,
    /// Rudder position x_r along the hull from the origin, m (negative: aft). REMUS 100: -0.8.
    pub rudder_x: f64,
    /// Propeller diameter D_p, m. REMUS 100: 0.14.
    pub propeller_diameter: f64,
    /// Propeller speed at throttle 1, rev/s. REMUS 100: 1525 rpm = 25.42 rev/s.
    pub propeller_max_rps: f64,
    /// Thrust deduction t, in [0, 1). REMUS 100: 0.1.
    pub thrust_deduction: f64,
    /// Wake fraction w (advance speed V_a = (1 - w) u_r), in [0, 1). REMUS 100: 0.056.
    pub wake_fraction: f64,
    /// Thrust coefficient K_T at advance ratio J = 0 (> 0). REMUS 100: 0.4566.
    pub kt_0: f64,
    /// Thrust coefficient K_T at J = `ja_max`. REMUS 100: 0.1798.
    pub kt_max: f64,
    /// Advance ratio of the linear K_T(J) fit's second point (> 0). REMUS 100: 0.6632.
    pub ja_max: f64,
    /// Rudder and propeller limits and lags.
    pub actuators: ActuatorLimits,
    /// Largest RK4 sub-step, s: a call to `step` with a longer `dt` takes equal sub-steps no
    /// longer than this. Typical: 0.05.
    pub max_substep: f64,
}

/// Lamb's k-factors of a prolate spheroid with semi-axes a > b: (k1, k2, k').
fn lamb_k_factors(a: f64, b: f64) -> (f64, f64, f64) {
    let e = (1.0 - (b / a).powi(2)).sqrt(); // eccentricity
    let e2 = e * e;
    let log = ((1.0 + e) / (1.0 - e)).ln();
    let alpha0 = 2.0 * (1.0 - e2) / (e2 * e) * (0.5 * log - e);
    let beta0 = 1.0 / e2 - (1.0 - e2) / (2.0 * e2 * e) * log;
    let k1 = alpha0 / (2.0 - alpha0);
    let k2 = beta0 / (2.0 - beta0);
    let k_prime =
        e2 * e2 * (beta0 - alpha0) / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * (beta0 - alpha0)));
    (k1, k2, k_prime)
}

impl Fossen3DofParams {
    /// The REMUS 100 preset: the horizontal-plane part of Fossen's REMUS 100 model (MSS
    /// `remus100.m`, 2024 calibration; Fossen 2021, Section 8.4.2; Allen et al. 2000), with a
    /// +-15 deg rudder. Mass and inertia are those of the prolate spheroid of the hull's length
    /// and diameter, added mass from Lamb's k-factors.
    pub fn remus100() -> Self {
        let length = 1.6;
        let diameter = 0.19;
        let rho = 1026.0;
        let (a, b) = (length / 2.0, diameter / 2.0);
        let mass = 4.0 / 3.0 * PI * rho * a * b * b;
        let inertia_z = mass * (a * a + b * b) / 5.0;
        let (k1, k2, k_prime) = lamb_k_factors(a, b);
        let added_mass_surge = k1 * mass;
        let added_mass_sway = k2 * mass;
        let added_inertia_yaw = k_prime * inertia_z;
        let (t1, t2, t6) = (20.0, 20.0, 1.0);
        let fin_area = 0.00665;
        Self {
            length,
            diameter,
            rho,
            mass,
            inertia_z,
            added_mass_surge,
            added_mass_sway,
            added_inertia_yaw,
            linear_damping_surge: (mass + added_mass_surge) / t1,
            linear_damping_sway: (mass + added_mass_sway) / t2,
            linear_damping_yaw: (inertia_z + added_inertia_yaw) / t6,
            linear_damping_decay: 3.0,
            drag_coefficient: 0.42,
            crossflow_drag_coefficient: hoerner_crossflow_coefficient(0.5),
            rudder_area: 2.0 * fin_area,
            rudder_lift_coefficient: 0.5,
            rudder_x: -a,
            propeller_diameter: 0.14,
            propeller_max_rps: 1525.0 / 60.0,
            thrust_deduction: 0.1,
            wake_fraction: 1.0 - 0.944,
            kt_0: 0.4566,
            kt_max: 0.1798,
            ja_max: 0.6632,
            actuators: ActuatorLimits::remus100(),
            max_substep: 0.05,
        }
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("length", self.length)?;
        positive("diameter", self.diameter)?;
        positive("rho", self.rho)?;
        positive("mass", self.mass)?;
        positive("inertia_z", self.inertia_z)?;
        non_negative("added_mass_surge", self.added_mass_surge)?;
        non_negative("added_mass_sway", self.added_mass_sway)?;
        non_negative("added_inertia_yaw", self.added_inertia_yaw)?;
        non_negative("linear_damping_surge", self.linear_damping_surge)?;
        non_negative("linear_damping_sway", self.linear_damping_sway)?;
        non_negative("linear_damping_yaw", self.linear_damping_yaw)?;
        non_negative("linear_damping_decay", self.linear_damping_decay)?;
        non_negative("drag_coefficient", self.drag_coefficient)?;
        non_negative(
            "crossflow_drag_coefficient",
            self.crossflow_drag_coefficient,
        )?;
        non_negative("rudder_area", self.rudder_area)?;
        non_negative("rudder_lift_coefficient", self.rudder_lift_coefficient)?;
        finite("rudder_x", self.rudder_x)?;
        positive("propeller_diameter", self.propeller_diameter)?;
        positive("propeller_max_rps", self.propeller_max_rps)?;
        in_range(
            "thrust_deduction",
            self.thrust_deduction,
            0.0,
            0.999,
            "must be in [0, 1)",
        )?;
        in_range(
            "wake_fraction",
            self.wake_fraction,
            0.0,
            0.999,
            "must be in [0, 1)",
        )?;
        positive("kt_0", self.kt_0)?;
        finite("kt_max", self.kt_max)?;
        positive("ja_max", self.ja_max)?;
        self.actuators.validate()?;
        positive("max_substep", self.max_substep)?;
        Ok(())
    }

    /// The hull's size.
    pub fn hull(&self) -> Hull {
        Hull {
            length: self.length,
            beam: self.diameter,
        }
    }

    /// Propeller thrust, N, at propeller speed `n` (rev/s) and relative surge speed `u_r` (m/s):
    /// the linear fit of K_T(J) of Allen et al. (2000) as used by Fossen; braking uses K_T(0).
    #[inline]
    pub fn propeller_thrust(&self, n: f64, u_r: f64) -> f64 {
        Terms::new(self).thrust(n, u_r)
    }

    /// The throttle whose steady straight-line speed in still water is `speed` (m/s), from the
    /// surge balance `(1 - t) T(n, u) = drag(u)`; `None` if `speed` is negative, non-finite or
    /// beyond what throttle 1 gives.
    pub fn throttle_for_speed(&self, speed: f64) -> Option<f64> {
        if !speed.is_finite() || speed < 0.0 {
            return None;
        }
        let d = self.propeller_diameter;
        let d4 = d * d * d * d;
        let drag = 0.5 * self.rho * self.drag_coefficient * self.frontal_area() * speed * speed
            + self.linear_damping_surge * (-self.linear_damping_decay * speed).exp() * speed;
        let qa = self.kt_0;
        let qb = (self.kt_max - self.kt_0) / self.ja_max * (1.0 - self.wake_fraction) * speed / d;
        let qc = -drag / ((1.0 - self.thrust_deduction) * self.rho * d4);
        let n = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        let throttle = n / self.propeller_max_rps;
        (throttle.is_finite() && throttle <= 1.0).then_some(throttle.max(0.0))
    }

    #[inline]
    fn frontal_area(&self) -> f64 {
        0.25 * PI * self.diameter * self.diameter
    }
}

/// Hoerner's 2-D cross-flow drag coefficient as a function of B/2T (digitised curve, as
/// tabulated in Fossen's MSS `Hoerner.m`), linearly interpolated.
pub fn hoerner_crossflow_coefficient(b_over_2t: f64) -> f64 {
    const X: [f64; 20] = [
        0.0109, 0.1766, 0.3530, 0.4519, 0.4728, 0.4929, 0.4933, 0.5585, 0.6464, 0.8336, 0.9880,
        1.3081, 1.6392, 1.8600, 2.3129, 2.6000, 3.0088, 3.4508, 3.7379, 4.0031,
    ];
    const Y: [f64; 20] = [
        1.9661, 1.9657, 1.8976, 1.7872, 1.5837, 1.2786, 1.2108, 1.0836, 0.9986, 0.8796, 0.8284,
        0.7599, 0.6914, 0.6571, 0.6307, 0.5962, 0.5868, 0.5859, 0.5599, 0.5593,
    ];
    if b_over_2t.is_nan() || b_over_2t <= X[0] {
        return Y[0];
    }
    for i in 1..X.len() {
        if b_over_2t <= X[i] {
            let s = (b_over_2t - X[i - 1]) / (X[i] - X[i - 1]);
            return Y[i - 1] + s * (Y[i] - Y[i - 1]);
        }
    }
    Y[Y.len() - 1]
}

/// The 3-DOF model: state, actuator state and parameters. Stepping allocates nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct Fossen3Dof {
    params: Fossen3DofParams,
    // Constants derived from `params` once.
    m11: f64,
    m22: f64,
    m66: f64,
    terms: Terms,
    state: VehicleState,
    /// `(sin, cos)` of the state's heading: the first Runge-Kutta stage of the next step needs
    /// it, and so does whoever places the hull in between.
    heading_sin_cos: (f64, f64),
    actuators: ActuatorState,
}

/// The parts of the model's terms that depend on the parameters alone, worked out once: each is
/// the leading part of its expression, evaluated in the same order, so the terms come out the
/// same to the bit as written in full.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Terms {
    /// `rho D_p^4`, and its product with K_T(0).
    rho_d4: f64,
    rho_d4_kt0: f64,
    kt_0: f64,
    /// The slope of K_T(J).
    slope: f64,
    /// `1 - w`, the share of the speed the propeller sees.
    inflow: f64,
    propeller_diameter: f64,
    /// `1 - t`, the share of the thrust that pushes the hull.
    push: f64,
    /// `rho / 2`.
    half_rho: f64,
    /// `-rho C_d A / 2`: the surge drag is this times the relative speed times `u_r`.
    drag: f64,
    /// `-c_decay`, the exponent of the damping's decay per unit speed.
    decay: f64,
    /// Half the hull length, the cross-flow's `k = rho D C_d,2D / 2` and `2 a^3 / 3`.
    a: f64,
    k: f64,
    a3: f64,
}

impl Terms {
    fn new(p: &Fossen3DofParams) -> Self {
        let d = p.propeller_diameter;
        let d4 = d * d * d * d;
        let a = 0.5 * p.length;
        Self {
            rho_d4: p.rho * d4,
            rho_d4_kt0: p.rho * d4 * p.kt_0,
            kt_0: p.kt_0,
            slope: (p.kt_max - p.kt_0) / p.ja_max,
            inflow: 1.0 - p.wake_fraction,
            propeller_diameter: d,
            push: 1.0 - p.thrust_deduction,
            half_rho: 0.5 * p.rho,
            drag: -0.5 * p.rho * p.drag_coefficient * p.frontal_area(),
            decay: -p.linear_damping_decay,
            a,
            k: 0.5 * p.rho * p.diameter * p.crossflow_drag_coefficient,
            a3: 2.0 * a * a * a / 3.0,
        }
    }

    /// [`Fossen3DofParams::propeller_thrust`].
    #[inline]
    fn thrust(&self, n: f64, u_r: f64) -> f64 {
        if n > 0.0 {
            let va = self.inflow * u_r.max(0.0);
            self.rho_d4 * (self.kt_0 * n * n + self.slope * (va / self.propeller_diameter) * n)
        } else {
            self.rho_d4_kt0 * n.abs() * n
        }
    }
}

/// State vector: u, v, r, x, y, psi, rudder, throttle.
type X = [f64; 8];

impl Fossen3Dof {
    /// A model with `params` (validated) starting in `initial` (must be finite), actuators at
    /// rest (rudder centred, propeller stopped).
    pub fn new(params: Fossen3DofParams, initial: VehicleState) -> Result<Self, ParamError> {
        params.validate()?;
        initial.validate()?;
        let mut state = initial;
        state.pose.heading = wrap_angle(state.pose.heading);
        Ok(Self {
            m11: params.mass + params.added_mass_surge,
            m22: params.mass + params.added_mass_sway,
            m66: params.inertia_z + params.added_inertia_yaw,
            terms: Terms::new(&params),
            params,
            heading_sin_cos: state.pose.heading.sin_cos(),
            state,
            actuators: ActuatorState::default(),
        })
    }

    /// The REMUS 100 preset starting in `initial`.
    pub fn remus100(initial: VehicleState) -> Result<Self, ParamError> {
        Self::new(Fossen3DofParams::remus100(), initial)
    }

    /// The parameters.
    pub fn params(&self) -> &Fossen3DofParams {
        &self.params
    }

    /// Replaces the state (must be finite); the actuators keep their positions.
    pub fn set_state(&mut self, state: VehicleState) -> Result<(), ParamError> {
        state.validate()?;
        self.state = state;
        self.state.pose.heading = wrap_angle(state.pose.heading);
        self.heading_sin_cos = self.state.pose.heading.sin_cos();
        Ok(())
    }

    /// Sets the actual actuator positions (saturated), e.g. to start a run at cruise throttle.
    pub fn set_actuators(&mut self, actual: ActuatorState) {
        let sat = self
            .params
            .actuators
            .saturate(&ActuatorCommand::new(actual.throttle, actual.rudder));
        self.actuators = ActuatorState {
            throttle: sat.throttle,
            rudder: sat.rudder,
        };
    }

    /// Cross-flow drag (sway force N, yaw moment N m): the strip-theory integrals
    /// `Y = -k int w|w| dx`, `N = -k int x w|w| dx` over the hull, `w = v_r + x r`,
    /// `k = rho D C_d,2D / 2`, evaluated in closed form (exact, no strips).
    #[inline]
    fn crossflow(&self, v_r: f64, r: f64) -> (f64, f64) {
        let Terms { a, k, a3, .. } = self.terms;
        let (y_int, n_int) = if v_r.abs() >= (r * a).abs() {
            // w keeps the sign of v_r along the hull: w|w| = sign * w^2, a polynomial.
            let sign = v_r.signum();
            (
                sign * (2.0 * a * v_r * v_r + r * r * a3),
                sign * 2.0 * v_r * r * a3,
            )
        } else if r.abs() >= 1e-60 || r.is_nan() {
            // w changes sign on the hull, so |r| a > |v_r| and dividing by r is well conditioned:
            // int w|w| dx = [w^2|w|/3] / r,  int x w|w| dx = [w^3|w|/4 - v_r w^2|w|/3] / r^2.
            let f = |w: f64| w * w * w.abs() / 3.0;
            let g = |w: f64| w * w * w * w.abs() / 4.0;
            let (w1, w2) = (v_r - r * a, v_r + r * a);
            (
                (f(w2) - f(w1)) / r,
                (g(w2) - g(w1) - v_r * (f(w2) - f(w1))) / (r * r),
            )
        } else {
            // A yaw rate so small that the powers of w above underflow, and the quotients with
            // them (to 0/0 once r^2 does: a start a subnormal distance off the line to its goal
            // gave a NaN state). The same integrals in s = v_r / r (|s| < a), w = r (x + s):
            // int w|w| dx = r|r| [t^2|t|/3], int x w|w| dx = r|r| [t^3|t|/4 - s t^2|t|/3], t = x + s.
            let f = |t: f64| t * t * t.abs() / 3.0;
            let g = |t: f64| t * t * t * t.abs() / 4.0;
            let s = v_r / r;
            let (t1, t2) = (s - a, s + a);
            let scale = r * r.abs();
            (
                scale * (f(t2) - f(t1)),
                scale * (g(t2) - g(t1) - s * (f(t2) - f(t1))),
            )
        };
        (-k * y_int, -k * n_int)
    }

    /// Time derivative of the full state under a saturated command and a world current;
    /// `heading_sin_cos` is `(sin, cos)` of `x`'s heading when it is known already.
    ///
    /// Always inlined: called on its own, it hands its result back through memory, and the
    /// integration's wide reads of it then wait on the narrow writes.
    #[inline(always)]
    fn derivative(
        &self,
        x: &X,
        cmd: &ActuatorCommand,
        current: DVec2,
        heading_sin_cos: Option<(f64, f64)>,
    ) -> X {
        let p = &self.params;
        let [u, v, r, _, _, psi, rudder, throttle] = *x;
        let (s, c) = heading_sin_cos.unwrap_or_else(|| psi.sin_cos());
        // Current in the body frame, and its rate of change seen from the rotating body.
        let u_c = c * current.x + s * current.y;
        let v_c = -s * current.x + c * current.y;
        let u_r = u - u_c;
        let v_r = v - v_c;
        let ur2 = u_r * u_r + v_r * v_r;
        let speed_r = ur2.sqrt();

        let terms = &self.terms;
        let n = throttle * p.propeller_max_rps;
        let x_prop = terms.push * terms.thrust(n, u_r);

        let lift = terms.half_rho * ur2 * p.rudder_area * p.rudder_lift_coefficient;
        let y_rudder = -lift * rudder;
        let x_rudder = -lift * rudder * rudder;
        let n_rudder = p.rudder_x * y_rudder;

        let x_drag = terms.drag * speed_r * u_r;
        let (y_cf, n_cf) = self.crossflow(v_r, r);

        let decay = (terms.decay * speed_r).exp();
        let d11 = p.linear_damping_surge * decay;
        let d22 = p.linear_damping_sway * decay;

        let m = p.mass;
        let u_dot = r * v_c + (x_prop + x_rudder + x_drag + m * r * v_r - d11 * u_r) / self.m11;
        let v_dot = -r * u_c + (y_rudder + y_cf - m * r * u_r - d22 * v_r) / self.m22;
        let r_dot = (n_rudder + n_cf - p.linear_damping_yaw * r) / self.m66;

        let act = p
            .actuators
            .derivative(cmd, ActuatorState { throttle, rudder });
        [
            u_dot,
            v_dot,
            r_dot,
            c * u - s * v,
            s * u + c * v,
            r,
            act.rudder,
            act.throttle,
        ]
    }
}

/// How many vehicles [`Fossen3Dof::step_all`] advances side by side.
const LANES: usize = 4;

impl Fossen3Dof {
    /// The state vector of the integration.
    fn packed(&self) -> X {
        let st = &self.state;
        [
            st.nu.u,
            st.nu.v,
            st.nu.r,
            st.pose.position.x,
            st.pose.position.y,
            st.pose.heading,
            self.actuators.rudder,
            self.actuators.throttle,
        ]
    }

    /// Takes the state back from the integration's state vector, and `(sin, cos)` of its
    /// heading.
    fn unpack(&mut self, x: &X, heading_sin_cos: (f64, f64)) {
        self.heading_sin_cos = heading_sin_cos;
        self.state.nu = BodyVelocity {
            u: x[0],
            v: x[1],
            r: x[2],
        };
        self.state.pose.position = DVec2::new(x[3], x[4]);
        self.state.pose.heading = x[5];
        self.actuators = ActuatorState {
            rudder: x[6],
            throttle: x[7],
        };
    }

    /// Advances up to `L` vehicles whose `dt` splits into the same sub-steps, side by side.
    fn advance<const L: usize>(
        chunk: &mut [Self],
        cmds: &[ActuatorCommand],
        current: DVec2,
        dt: TimeStep,
    ) {
        let lanes = chunk.len().min(cmds.len()).min(L);
        if lanes == 0 {
            return;
        }
        let (count, h) = substeps(dt.seconds(), chunk[0].params.max_substep);
        let mut sat = [ActuatorCommand::default(); L];
        let mut xs = [[0.0; 8]; L];
        let mut sin_cos = [(0.0, 1.0); L];
        for i in 0..lanes {
            sat[i] = chunk[i].params.actuators.saturate(&cmds[i]);
            xs[i] = chunk[i].packed();
            sin_cos[i] = chunk[i].heading_sin_cos;
        }
        for _ in 0..count {
            // The first stage starts from the sub-step's starting state, whose heading's sine
            // and cosine are known.
            rk4_lanes(
                &mut xs,
                lanes,
                h,
                #[inline(always)]
                |i, x, first| chunk[i].derivative(x, &sat[i], current, first.then_some(sin_cos[i])),
            );
            for ((vehicle, x), sc) in chunk[..lanes].iter().zip(&mut xs).zip(&mut sin_cos) {
                x[5] = wrap_angle(x[5]);
                let [.., rudder, throttle] = &mut *x;
                vehicle.params.actuators.clamp_in_place(rudder, throttle);
                *sc = x[5].sin_cos();
            }
        }
        for ((vehicle, x), &sc) in chunk[..lanes].iter_mut().zip(&xs).zip(&sin_cos) {
            vehicle.unpack(x, sc);
        }
    }
}

impl Vehicle for Fossen3Dof {
    fn step(&mut self, cmd: &ActuatorCommand, current_in_world: DVec2, dt: TimeStep) {
        let current = sanitize_current(current_in_world);
        Self::advance::<1>(
            std::slice::from_mut(self),
            std::slice::from_ref(cmd),
            current,
            dt,
        );
    }

    /// Four vehicles at a time, stage by stage of the Runge-Kutta step (see
    /// `rk4_lanes`): a few at once keep the processor busy while one waits on its
    /// sines, exponentials and divisions.
    fn step_all(
        vehicles: &mut [Self],
        cmds: &[ActuatorCommand],
        current_in_world: DVec2,
        dt: TimeStep,
    ) {
        let current = sanitize_current(current_in_world);
        let n = vehicles.len().min(cmds.len());
        for (chunk, cmds) in vehicles[..n].chunks_mut(LANES).zip(cmds[..n].chunks(LANES)) {
            let split = substeps(dt.seconds(), chunk[0].params.max_substep);
            if chunk
                .iter()
                .all(|v| substeps(dt.seconds(), v.params.max_substep) == split)
            {
                Self::advance::<LANES>(chunk, cmds, current, dt);
            } else {
                for (vehicle, cmd) in chunk.iter_mut().zip(cmds) {
                    Self::advance::<1>(
                        std::slice::from_mut(vehicle),
                        std::slice::from_ref(cmd),
                        current,
                        dt,
                    );
                }
            }
        }
    }

    fn state(&self) -> &VehicleState {
        &self.state
    }

    fn actuators(&self) -> ActuatorState {
        self.actuators
    }

    fn hull(&self) -> Hull {
        self.params.hull()
    }

    fn heading_vector(&self) -> DVec2 {
        let (sin, cos) = self.heading_sin_cos;
        DVec2::new(cos, sin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shoal_geom::Pose;

    #[test]
    fn remus_preset_matches_published_mass_and_size() {
        let p = Fossen3DofParams::remus100();
        p.validate().unwrap();
        assert!((p.mass - 31.0).abs() < 0.5, "mass {}", p.mass);
        assert_eq!(p.length, 1.6);
        assert!((p.crossflow_drag_coefficient - 1.1977).abs() < 1e-3);
        // Lamb's factors for L/D = 8.4: k1 ~ 0.027, k2 ~ 0.95, k' ~ 0.85.
        let (k1, k2, kp) = lamb_k_factors(0.8, 0.095);
        assert!(
            (k1 - 0.027).abs() < 1e-3 && (k2 - 0.949).abs() < 2e-3 && (kp - 0.851).abs() < 2e-3
        );
    }

    #[test]
    fn closed_form_crossflow_matches_fine_strips() {
        let auv = Fossen3Dof::remus100(VehicleState::default()).unwrap();
        let p = auv.params;
        let strips = 20_000;
        let dx = p.length / strips as f64;
        let k = 0.5 * p.rho * p.diameter * p.crossflow_drag_coefficient * dx;
        for (v, r) in [
            (0.3, 0.1),
            (-0.2, 0.4),
            (0.0, -0.5),
            (0.05, 0.0),
            (0.1, -0.125),
            (0.0, 0.0),
        ] {
            let (mut y, mut n) = (0.0, 0.0);
            for i in 0..strips {
                let x = -0.5 * p.length + (i as f64 + 0.5) * dx;
                let w = v + x * r;
                y -= k * w * w.abs();
                n -= k * x * w * w.abs();
            }
            let (yc, nc) = auv.crossflow(v, r);
            assert!(
                (yc - y).abs() < 1e-6 && (nc - n).abs() < 1e-6,
                "({v}, {r}): {yc} {nc} vs {y} {n}"
            );
        }
    }

    /// A yaw rate whose square underflows gave 0/0 in the cross-flow's closed form, and a NaN
    /// state one step later (found by fuzzing: a start 1e-308 m off the line to the goal).
    #[test]
    fn crossflow_of_a_vanishing_yaw_rate_is_finite_and_vanishes() {
        let auv = Fossen3Dof::remus100(VehicleState::default()).unwrap();
        let a = 0.5 * auv.params.length;
        for r in [
            1e-150, 1e-160, 1e-200, 1e-300, 1e-311, 5e-324, -1e-170, -5e-324,
        ] {
            for share in [0.0, 0.5, -0.99] {
                let v = share * r * a;
                let (y, n) = auv.crossflow(v, r);
                assert!(y.is_finite() && n.is_finite(), "({v:e}, {r:e}): {y} {n}");
                assert!(
                    y.abs() < 1e-290 && n.abs() < 1e-290,
                    "({v:e}, {r:e}): {y} {n}"
                );
            }
        }
        // At a fixed v_r / r the forces scale as r|r|: the scaled form (r = 1e-100) agrees with
        // the closed form (r = 1).
        let (y1, n1) = auv.crossflow(0.3 * a, 1.0);
        let r = 1e-100;
        let (y, n) = auv.crossflow(0.3 * a * r, r);
        assert!((y / (r * r) - y1).abs() < 1e-9 * y1.abs(), "{y:e} {y1:e}");
        assert!((n / (r * r) - n1).abs() < 1e-9 * n1.abs(), "{n:e} {n1:e}");
        // Either side of the switch between the two forms, the forces scale alike.
        for r in [1.0000001e-60, 0.9999999e-60] {
            let (y, n) = auv.crossflow(0.3 * a * r, r);
            assert!(
                (y / (r * r) - y1).abs() < 1e-6 * y1.abs(),
                "{r:e}: {y:e} {y1:e}"
            );
            assert!(
                (n / (r * r) - n1).abs() < 1e-6 * n1.abs(),
                "{r:e}: {n:e} {n1:e}"
            );
        }

        let mut heading_off = Fossen3Dof::remus100(VehicleState::cruising(
            Pose::new(DVec2::new(0.0, 1e-308), -1.9e-311),
            1.5,
        ))
        .unwrap();
        let dt = TimeStep::new(0.05).unwrap();
        for _ in 0..100 {
            heading_off.step(&ActuatorCommand::new(0.6, 1e-300), DVec2::ZERO, dt);
        }
        let s = heading_off.state();
        assert!(s.pose.position.is_finite() && s.pose.heading.is_finite() && s.nu.r.is_finite());
    }

    #[test]
    fn throttle_for_speed_inverts_the_surge_balance() {
        let p = Fossen3DofParams::remus100();
        let t = p.throttle_for_speed(1.5).unwrap();
        let n = t * p.propeller_max_rps;
        let thrust = (1.0 - p.thrust_deduction) * p.propeller_thrust(n, 1.5);
        let drag = 0.5 * p.rho * p.drag_coefficient * p.frontal_area() * 2.25
            + p.linear_damping_surge * (-4.5f64).exp() * 1.5;
        assert!((thrust - drag).abs() < 1e-9);
        assert!(p.throttle_for_speed(5.0).is_none());
        assert!(p.throttle_for_speed(f64::NAN).is_none());
    }
}
