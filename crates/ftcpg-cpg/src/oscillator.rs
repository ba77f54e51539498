//! Eqs. (1)–(3): four amplitude-phase oscillators, integrated with semi-implicit Euler.

use core::f32::consts::TAU;

use crate::drive::Drive;
use crate::params::CpgParams;

/// Length of the oscillator state the policies observe: {r_x, ṙ_x, r_y, ṙ_y, θ, θ̇} × 4 legs.
pub const CPG_STATE_DIM: usize = 24;

/// The oscillator state of the four legs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillators {
    pub r_x: [f32; 4],
    pub r_x_dot: [f32; 4],
    pub r_y: [f32; 4],
    pub r_y_dot: [f32; 4],
    /// Phases, kept in [0, 2π).
    pub theta: [f32; 4],
    /// Phase velocities, rad/s, as of the last step.
    pub theta_dot: [f32; 4],
}

impl Oscillators {
    /// Amplitudes at rest in the middle of the μ range (no step), phases as given.
    pub fn new(params: &CpgParams, theta: [f32; 4]) -> Self {
        let mid = 0.5 * (params.mu_range[0] + params.mu_range[1]);
        Self {
            r_x: [mid; 4],
            r_x_dot: [0.0; 4],
            r_y: [mid; 4],
            r_y_dot: [0.0; 4],
            theta: theta.map(wrap_phase),
            theta_dot: [0.0; 4],
        }
    }

    /// At rest with the phases of the configured gait.
    pub fn at_gait(params: &CpgParams) -> Self {
        Self::new(params, params.gait.phase_offsets())
    }

    /// Advances eqs. (1)–(3) by `dt` seconds.
    pub fn step(&mut self, params: &CpgParams, drive: &Drive, dt: f32) {
        let (ax, ay) = (params.convergence_x, params.convergence_y);
        let phi = params.gait.phase_biases();
        let w = &params.coupling_weights;
        let mut theta_dot = [0.0; 4];
        for i in 0..4 {
            let mut coupling = 0.0;
            for j in 0..4 {
                if w[i][j] != 0.0 {
                    coupling += (self.r_x[j] + self.r_y[j])
                        * w[i][j]
                        * libm::sinf(self.theta[j] - self.theta[i] - phi[i][j]);
                }
            }
            theta_dot[i] = TAU * drive.omega[i] + 0.5 * coupling;
        }
        for i in 0..4 {
            let rx_ddot = ax * (0.25 * ax * (drive.mu_x[i] - self.r_x[i]) - self.r_x_dot[i]);
            let ry_ddot = ay * (0.25 * ay * (drive.mu_y[i] - self.r_y[i]) - self.r_y_dot[i]);
            self.r_x_dot[i] += rx_ddot * dt;
            self.r_y_dot[i] += ry_ddot * dt;
            self.r_x[i] += self.r_x_dot[i] * dt;
            self.r_y[i] += self.r_y_dot[i] * dt;
            self.theta[i] = wrap_phase(self.theta[i] + theta_dot[i] * dt);
        }
        self.theta_dot = theta_dot;
    }

    /// The state in the order the policies observe it: r_x, ṙ_x, r_y, ṙ_y, θ, θ̇ (4 each).
    pub fn observation(&self) -> [f32; CPG_STATE_DIM] {
        let mut o = [0.0; CPG_STATE_DIM];
        for (k, part) in [
            self.r_x,
            self.r_x_dot,
            self.r_y,
            self.r_y_dot,
            self.theta,
            self.theta_dot,
        ]
        .iter()
        .enumerate()
        {
            o[4 * k..4 * k + 4].copy_from_slice(part);
        }
        o
    }

    pub fn is_finite(&self) -> bool {
        self.observation().iter().all(|v| v.is_finite())
    }
}

fn wrap_phase(theta: f32) -> f32 {
    let t = libm::fmodf(theta, TAU);
    let t = if t < 0.0 { t + TAU } else { t };
    // fmodf of a value just below 0 can round up to exactly TAU.
    if t >= TAU { 0.0 } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::drive::Modulation;
    use crate::gait::Gait;
    use proptest::prelude::*;

    const DT: f32 = 0.005;

    fn run(params: &CpgParams, osc: &mut Oscillators, drive: &Drive, seconds: f32) {
        for _ in 0..(seconds / DT).round() as usize {
            osc.step(params, drive, DT);
        }
    }

    #[test]
    fn amplitudes_converge_to_g_mu_without_coupling() {
        let params = CpgParams::default().with_uniform_coupling(0.0);
        let m = Modulation {
            mu_x: [1.0, 1.3, 1.7, 2.0],
            mu_y: [2.0, 1.6, 1.2, 1.0],
            omega: [1.0; 4],
        };
        let drive = Drive::new(&params, &m, None);
        let mut osc = Oscillators::at_gait(&params);
        run(&params, &mut osc, &drive, 0.5);
        for i in 0..4 {
            assert!(
                (osc.r_x[i] - m.mu_x[i]).abs() < 1e-3,
                "r_x[{i}] = {}",
                osc.r_x[i]
            );
            assert!(
                (osc.r_y[i] - m.mu_y[i]).abs() < 1e-3,
                "r_y[{i}] = {}",
                osc.r_y[i]
            );
            assert!(osc.r_x_dot[i].abs() < 1e-2);
        }
        // Critically damped (double pole at −a/2): no overshoot past the target.
        let mut osc = Oscillators::new(&params, [0.0; 4]);
        let up = Drive::new(&params, &Modulation::uniform(2.0, 2.0, 1.0), None);
        for _ in 0..200 {
            osc.step(&params, &up, DT);
            assert!(osc.r_x[0] <= 2.0 + 1e-4);
        }
    }

    #[test]
    fn phases_advance_at_g_omega_without_coupling() {
        let params = CpgParams::default().with_uniform_coupling(0.0);
        let omega = [0.5, 1.0, 2.0, 3.25];
        let drive = Drive::new(
            &params,
            &Modulation {
                omega,
                ..Modulation::uniform(1.5, 1.5, 0.0)
            },
            None,
        );
        let mut osc = Oscillators::new(&params, [0.0; 4]);
        let steps = 37;
        run(&params, &mut osc, &drive, steps as f32 * DT);
        for i in 0..4 {
            assert_eq!(osc.theta_dot[i], TAU * omega[i]);
            let expected = wrap_phase(TAU * omega[i] * DT * steps as f32);
            let d = libm::sinf(0.5 * (osc.theta[i] - expected)).abs();
            assert!(d < 1e-4, "leg {i}: {} vs {expected}", osc.theta[i]);
        }
    }

    fn phase_error(osc: &Oscillators, gait: Gait) -> f32 {
        let psi = gait.phase_offsets();
        (1..4)
            .map(|j| {
                let d = (osc.theta[j] - osc.theta[0]) - (psi[j] - psi[0]);
                libm::fabsf(libm::atan2f(libm::sinf(d), libm::cosf(d)))
            })
            .fold(0.0, f32::max)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Random initial phases lock onto each gait's offsets under its coupling.
        #[test]
        fn coupling_pulls_random_phases_to_the_gait(
            theta in proptest::array::uniform4(0.0f32..TAU),
            gait in proptest::sample::select(Gait::ALL.to_vec()),
        ) {
            let params = CpgParams::default().with_gait(gait);
            let drive = Drive::new(&params, &Modulation::uniform(1.5, 1.5, 2.0), None);
            let mut osc = Oscillators::new(&params, theta);
            run(&params, &mut osc, &drive, 20.0);
            prop_assert!(phase_error(&osc, gait) < 0.01, "error {} from {theta:?}", phase_error(&osc, gait));
        }
    }

    #[test]
    fn observation_layout() {
        let params = CpgParams::default();
        let osc = Oscillators::at_gait(&params);
        let o = osc.observation();
        assert_eq!(&o[16..20], &Gait::Trot.phase_offsets());
        assert_eq!(&o[0..4], &[1.5; 4]);
        assert!(wrap_phase(-1e-9) < TAU && wrap_phase(-1e-9) >= 0.0);
    }
}
