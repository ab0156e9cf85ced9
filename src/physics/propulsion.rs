//! Propulsion and mass (model §5): the vacuum thrust table, thrust at altitude, Isp from the
//! table, and the propellant burned as an exact function of time. Because dm/dt = −Tvac/(Isp·g_s)
//! with Isp = ∫Tvac dt / W_p, the burned weight is W_p·I(t)/I_total, where I(t) is the (exactly
//! integrable) impulse of the piecewise-linear table: the propellant is used up exactly at the end
//! of the table, whatever the time step.

use super::atmosphere::SEA_LEVEL_PRESSURE_PSF;
use super::table::{segment_within_indexed, SegmentIndex};
use crate::deck::Stage;

/// A stage's motor, prepared for the integration loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    times_s: Vec<f64>,
    times_index: SegmentIndex,
    vacuum_thrust_lbf: Vec<f64>,
    /// Cumulative vacuum impulse at each table point, lbf·s.
    impulse_lbf_s: Vec<f64>,
    exit_area_ft2: f64,
    propellant_weight_lb: f64,
}

/// Vacuum thrust from an input thrust: sea-level input gains p0·A_e where the motor is firing
/// (model §5; the manual's table keeps its zero rows at zero: 0 → 0, 84.7183 → 120.0593).
pub fn vacuum_thrust_lbf(input_lbf: f64, input_is_vacuum: bool, exit_area_ft2: f64) -> f64 {
    if input_is_vacuum || input_lbf <= 0.0 {
        input_lbf
    } else {
        input_lbf + SEA_LEVEL_PRESSURE_PSF * exit_area_ft2
    }
}

impl Motor {
    /// The stage's motor, or `None` when it has no thrust (a dart).
    pub fn from_stage(stage: &Stage) -> Option<Motor> {
        if !stage.has_motor() {
            return None;
        }
        let times_s: Vec<f64> = stage.thrust.iter().map(|p| p.time_s).collect();
        let vacuum_thrust_lbf: Vec<f64> = stage
            .thrust
            .iter()
            .map(|p| {
                vacuum_thrust_lbf(
                    p.thrust_lbf,
                    stage.thrust_is_vacuum,
                    stage.nozzle_exit_area_ft2,
                )
            })
            .collect();
        let mut impulse_lbf_s = Vec::with_capacity(times_s.len());
        let mut total = 0.0;
        for i in 0..times_s.len() {
            if i > 0 {
                total += 0.5
                    * (vacuum_thrust_lbf[i] + vacuum_thrust_lbf[i - 1])
                    * (times_s[i] - times_s[i - 1]);
            }
            impulse_lbf_s.push(total);
        }
        Some(Motor {
            times_index: SegmentIndex::new(&times_s),
            times_s,
            vacuum_thrust_lbf,
            impulse_lbf_s,
            exit_area_ft2: stage.nozzle_exit_area_ft2,
            propellant_weight_lb: stage.propellant_weight_lb,
        })
    }

    /// Time of the last table point: burnout, s from ignition.
    pub fn burn_time_s(&self) -> f64 {
        self.times_s.last().copied().unwrap_or(0.0)
    }

    /// The first table time strictly after `t` s from ignition (where the thrust curve kinks).
    /// A binary search of the (validated, increasing) times: precise mode asks at every step
    /// of powered flight, and a table of many rows lands a step on each of them.
    pub fn point_after(&self, t: f64) -> Option<f64> {
        if t.is_nan() {
            return None;
        }
        let i = self.times_s.partition_point(|&k| k <= t);
        self.times_s.get(i).copied()
    }

    /// Total vacuum impulse ∫Tvac dt, lbf·s (the workbook's "total impulse" cell).
    pub fn total_impulse_lbf_s(&self) -> f64 {
        self.impulse_lbf_s.last().copied().unwrap_or(0.0)
    }

    /// Vacuum specific impulse, s: Isp = ∫Tvac dt / W_p (model §5).
    pub fn vacuum_isp_s(&self) -> f64 {
        self.total_impulse_lbf_s() / self.propellant_weight_lb
    }

    /// Vacuum thrust at `t` s after ignition: linear between points, zero outside the table.
    pub fn vacuum_thrust_at(&self, t: f64) -> f64 {
        self.vacuum_thrust_in(self.segment(t), t)
    }

    /// The table segment holding `t`, if `t` is inside the table.
    fn segment(&self, t: f64) -> Option<usize> {
        segment_within_indexed(&self.times_s, &self.times_index, t)
    }

    /// The vacuum thrust at `t` in `segment` (as [`Motor::segment`] finds it).
    fn vacuum_thrust_in(&self, segment: Option<usize>, t: f64) -> f64 {
        match segment {
            Some(i) => super::table::lerp(
                self.times_s[i],
                self.vacuum_thrust_lbf[i],
                self.times_s[i + 1],
                self.vacuum_thrust_lbf[i + 1],
                t,
            ),
            None => 0.0,
        }
    }

    /// Thrust at altitude: T = Tvac − p·A_e, never negative (model §5). The engine takes it
    /// from [`Motor::thrust_and_burned_lb`]; this is the formula that is tested against.
    #[cfg(test)]
    pub fn thrust_at(&self, t: f64, pressure_psf: f64) -> f64 {
        self.thrust_from_vacuum(self.vacuum_thrust_at(t), pressure_psf)
    }

    /// Tvac − p·A_e before it is clipped at zero: the motor thrusts exactly where this is
    /// positive (p·A_e ≥ 0), so its sign change inside a table segment is the back-pressure
    /// cut-off the precise engine lands a step on (model §5).
    pub fn thrust_margin_lbf(&self, t: f64, pressure_psf: f64) -> f64 {
        self.vacuum_thrust_at(t) - pressure_psf * self.exit_area_ft2
    }

    /// Nozzle exit area A_e, ft²: without it there is no back-pressure cut-off.
    pub fn exit_area_ft2(&self) -> f64 {
        self.exit_area_ft2
    }

    /// T = Tvac − p·A_e, never negative, and none without vacuum thrust.
    fn thrust_from_vacuum(&self, tvac: f64, pressure_psf: f64) -> f64 {
        if tvac <= 0.0 {
            0.0
        } else {
            (tvac - pressure_psf * self.exit_area_ft2).max(0.0)
        }
    }

    /// Vacuum impulse delivered from ignition to `t`, lbf·s, exact for the linear table.
    pub fn impulse_at(&self, t: f64) -> f64 {
        self.impulse_in(self.segment(t), t, self.vacuum_thrust_at(t))
    }

    /// The impulse to `t` in `segment`, where the vacuum thrust is `tvac`.
    fn impulse_in(&self, segment: Option<usize>, t: f64, tvac: f64) -> f64 {
        match (self.times_s.first(), segment) {
            (None, _) => 0.0,
            (Some(&t0), _) if t <= t0 => 0.0,
            (_, Some(i)) => {
                self.impulse_lbf_s[i]
                    + 0.5 * (self.vacuum_thrust_lbf[i] + tvac) * (t - self.times_s[i])
            }
            (_, None) => self.total_impulse_lbf_s(),
        }
    }

    /// [`Motor::thrust_at`] and [`Motor::burned_weight_lb`] at once, from one table lookup (the
    /// hot loop needs both at every derivative of powered flight); the same values bit for bit.
    pub fn thrust_and_burned_lb(&self, t: f64, pressure_psf: f64) -> (f64, f64) {
        let segment = self.segment(t);
        let tvac = self.vacuum_thrust_in(segment, t);
        (
            self.thrust_from_vacuum(tvac, pressure_psf),
            self.burned_from_impulse(self.impulse_in(segment, t, tvac)),
        )
    }

    /// Propellant weight burned by `t` s after ignition, lb: W_p·I(t)/I_total.
    pub fn burned_weight_lb(&self, t: f64) -> f64 {
        self.burned_from_impulse(self.impulse_at(t))
    }

    /// W_p·I/I_total for an impulse I delivered.
    fn burned_from_impulse(&self, impulse_lbf_s: f64) -> f64 {
        let total = self.total_impulse_lbf_s();
        if total <= 0.0 {
            0.0
        } else {
            self.propellant_weight_lb * impulse_lbf_s / total
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::{manual_single_stage, MANUAL_NOZZLE_EXIT_AREA_FT2};

    #[test]
    fn manual_vacuum_correction() {
        // ✔ model §5: 84.7183 lbf sea level → 120.0593 lbf vacuum; zero stays zero.
        let v = vacuum_thrust_lbf(84.7183, false, MANUAL_NOZZLE_EXIT_AREA_FT2);
        assert_eq!((v * 1e4).round() / 1e4, 120.0593);
        assert_eq!(
            vacuum_thrust_lbf(0.0, false, MANUAL_NOZZLE_EXIT_AREA_FT2),
            0.0
        );
        assert_eq!(vacuum_thrust_lbf(84.7183, true, 1.0), 84.7183);
    }

    #[test]
    fn thrust_and_burned_together_are_the_two_alone() {
        let deck = manual_single_stage();
        let m = Motor::from_stage(&deck.stages[0]).unwrap();
        for k in -10..=1200 {
            let t = k as f64 * 0.00731;
            for p in [0.0, 500.0, 2116.2, 9000.0] {
                let (thrust, burned) = m.thrust_and_burned_lb(t, p);
                assert_eq!(thrust.to_bits(), m.thrust_at(t, p).to_bits(), "{t} {p}");
                assert_eq!(burned.to_bits(), m.burned_weight_lb(t).to_bits(), "{t}");
            }
        }
    }

    #[test]
    fn the_point_after_a_time_is_the_first_table_time_beyond_it() {
        let deck = manual_single_stage();
        let m = Motor::from_stage(&deck.stages[0]).unwrap();
        let times: Vec<f64> = deck.stages[0].thrust.iter().map(|p| p.time_s).collect();
        let mut probes: Vec<f64> = (-10..=800).map(|k| k as f64 * 0.00937).collect();
        probes.extend(&times);
        for t in probes {
            let expected = times.iter().copied().find(|&k| k > t);
            assert_eq!(m.point_after(t), expected, "{t}");
        }
        assert_eq!(m.point_after(m.burn_time_s()), None);
        assert_eq!(m.point_after(f64::NAN), None);
    }

    #[test]
    fn propellant_is_used_up_exactly_at_the_end_of_the_table() {
        let deck = manual_single_stage();
        let m = Motor::from_stage(&deck.stages[0]).unwrap();
        assert_eq!(m.burned_weight_lb(m.burn_time_s()), 10.0);
        assert_eq!(m.burned_weight_lb(m.burn_time_s() + 5.0), 10.0);
        assert_eq!(m.burned_weight_lb(0.0), 0.0);
        // The cumulative impulse is the integral of the interpolated thrust: compare with a
        // fine midpoint quadrature.
        let t_end = 3.3;
        let n = 200_000;
        let h = t_end / n as f64;
        let q: f64 = (0..n)
            .map(|k| m.vacuum_thrust_at((k as f64 + 0.5) * h) * h)
            .sum();
        assert!(
            (q - m.impulse_at(t_end)).abs() < 1e-6,
            "{q} vs {}",
            m.impulse_at(t_end)
        );
    }

    #[test]
    fn thrust_at_altitude_subtracts_exit_pressure() {
        let deck = manual_single_stage();
        let m = Motor::from_stage(&deck.stages[0]).unwrap();
        let t = 1.0;
        let sl = m.thrust_at(t, SEA_LEVEL_PRESSURE_PSF);
        let vac = m.thrust_at(t, 0.0);
        assert!((vac - sl - SEA_LEVEL_PRESSURE_PSF * MANUAL_NOZZLE_EXIT_AREA_FT2).abs() < 1e-9);
        assert_eq!(m.thrust_at(-0.1, 0.0), 0.0);
        assert_eq!(m.thrust_at(7.0, 0.0), 0.0);
        // Isp of the manual motor: about 2200 lbf·s of vacuum impulse over 10 lb.
        assert!(m.vacuum_isp_s() > 200.0 && m.vacuum_isp_s() < 300.0);
    }
}
