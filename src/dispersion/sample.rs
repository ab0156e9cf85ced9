//! One run of a study: its perturbations δ drawn from (seed, run index) alone, and the varied
//! deck. The generator is ChaCha8 keyed by the seed with the run index as its stream number, so
//! run i draws the same numbers whichever thread, process or machine flies it (model §2: a run
//! is a pure function of its deck — here of (deck, seed, index)).

use super::uncertainty::{ChuteId, Distribution, Parameter, Uncertainties, Uncertainty};
use crate::deck::{Deck, DeployTrigger, PhaseId, PhaseKind};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution as _, StandardNormal, StandardUniform};

/// The δ of every uncertainty for run `index`, in the model's order.
pub fn draw(model: &Uncertainties, seed: u64, index: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    model
        .uncertainty
        .iter()
        .map(|u| {
            // Every entry draws exactly one number, whatever its σ, so adding or zeroing one
            // uncertainty does not shift the others' draws.
            let z = match u.distribution {
                Distribution::Normal => StandardNormal.sample(&mut rng),
                Distribution::Uniform => {
                    let x: f64 = StandardUniform.sample(&mut rng);
                    3f64.sqrt() * (2.0 * x - 1.0)
                }
            };
            u.sigma * z
        })
        .collect()
}

/// Why a draw cannot be applied to a deck.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ApplyError {
    /// A burn-time scale that would reverse time.
    #[error("burn time scale 1 + δ = {scale} is not positive")]
    BurnTimeScale {
        /// 1 + δ.
        scale: f64,
    },
    /// A chute parameter whose uncertainty names no chute.
    #[error("a chute parameter without a chute")]
    NoChute,
}

/// The nominal deck with the perturbations applied (`deltas` as [`draw`] returns them). A δ of
/// zero leaves its input bit for bit as it was.
pub fn apply(nominal: &Deck, model: &Uncertainties, deltas: &[f64]) -> Result<Deck, ApplyError> {
    apply_to(nominal.clone(), model, deltas)
}

/// [`apply`] to a deck the caller already copied.
pub(super) fn apply_to(
    mut deck: Deck,
    model: &Uncertainties,
    deltas: &[f64],
) -> Result<Deck, ApplyError> {
    for (u, &d) in model.uncertainty.iter().zip(deltas) {
        if d != 0.0 {
            apply_one(&mut deck, u, d)?;
        }
    }
    Ok(deck)
}

fn apply_one(deck: &mut Deck, u: &Uncertainty, d: f64) -> Result<(), ApplyError> {
    let stages: Vec<usize> = match u.stage {
        Some(n) => vec![n - 1],
        None => (0..deck.stages.len()).collect(),
    };
    match u.parameter {
        Parameter::ThrustScale => {
            for &i in &stages {
                for p in &mut deck.stages[i].thrust {
                    p.thrust_lbf *= 1.0 + d;
                }
            }
        }
        Parameter::BurnTimeScale => {
            let k = 1.0 + d;
            if k <= 0.0 {
                return Err(ApplyError::BurnTimeScale { scale: k });
            }
            for &i in &stages {
                if !deck.stages[i].has_motor() {
                    continue;
                }
                for p in &mut deck.stages[i].thrust {
                    p.time_s *= k;
                    p.thrust_lbf /= k;
                }
                stretch_powered_phase(deck, i + 1, k);
            }
        }
        Parameter::PropellantWeight => {
            for &i in &stages {
                deck.stages[i].propellant_weight_lb += d;
            }
        }
        Parameter::StructureWeight => {
            for &i in &stages {
                deck.stages[i].structure_weight_lb += d;
            }
        }
        Parameter::CdScale => {
            for &i in &stages {
                for p in &mut deck.stages[i].drag {
                    p.cd_power_on *= 1.0 + d;
                    p.cp_base *= 1.0 + d;
                }
            }
        }
        Parameter::QuadrantElevation => deck.initial.quadrant_elevation_deg += d,
        Parameter::Azimuth => deck.initial.azimuth_deg += d,
        Parameter::LaunchTemperature => deck.site.launch_temperature_f += d,
        Parameter::WindSpeedScale => {
            for p in &mut deck.wind.profile {
                p.north_fps *= 1.0 + d;
                p.east_fps *= 1.0 + d;
            }
        }
        Parameter::WindDirection => {
            // Clockwise seen from above: north turns towards east.
            let (s, c) = d.to_radians().sin_cos();
            for p in &mut deck.wind.profile {
                let (n, e) = (p.north_fps, p.east_fps);
                p.north_fps = n * c - e * s;
                p.east_fps = n * s + e * c;
            }
        }
        Parameter::ChuteCdScale => chute_mut(deck, u.chute)?.cd *= 1.0 + d,
        Parameter::DeploymentDelay => delay_deployment(deck, u.chute, d)?,
        Parameter::SeparationDelay => {
            for &i in &stages {
                // The coast after stage n's burn: phases 5 and 8 (model §7).
                if let Some(p) = [5usize, 8].get(i) {
                    lengthen(deck, PhaseId(*p as u8), d);
                }
            }
        }
    }
    Ok(())
}

fn chute_mut(
    deck: &mut Deck,
    chute: Option<ChuteId>,
) -> Result<&mut crate::deck::Chute, ApplyError> {
    let c = &mut deck.chutes;
    match chute {
        Some(ChuteId::Drogue) => Ok(&mut c.drogue),
        Some(ChuteId::Main) => Ok(&mut c.main),
        Some(ChuteId::PreIgnition) => Ok(&mut c.pre_ignition),
        None => Err(ApplyError::NoChute),
    }
}

/// The powered schedule of stage `n` stretched by `k`: phase 4 so that the launcher and powered
/// durations together (burnout after ignition, model §7) scale by k; phases 7 and 10 by k.
fn stretch_powered_phase(deck: &mut Deck, n: usize, k: f64) {
    let Some(powered) = [4u8, 7, 10].get(n - 1).map(|&p| PhaseId(p)) else {
        return;
    };
    let i = powered.index();
    if powered.0 == 4 {
        let launcher = deck.phase(PhaseId(3)).duration_s;
        let total = launcher + deck.phases[i].duration_s;
        deck.phases[i].duration_s = (total * k - launcher).max(0.0);
    } else {
        deck.phases[i].duration_s *= k;
    }
}

/// Phase `p` lasts `d` seconds longer (never less than 0).
fn lengthen(deck: &mut Deck, p: PhaseId, d: f64) {
    if let Some(s) = deck.phases.get_mut(p.index()) {
        s.duration_s = (s.duration_s + d).max(0.0);
    }
}

/// The chute opens `d` s later: a chute on a trigger (apogee, altitude) opens `d` s later
/// after its trigger fires (its delay after the trigger, never below 0: a timer cannot open
/// it before the trigger); a scheduled one's deployment time moves, or (scheduled from the
/// phase table) the phase before it lasts `d` longer and the chute phase `d` shorter, so what
/// follows keeps its time.
fn delay_deployment(deck: &mut Deck, chute: Option<ChuteId>, d: f64) -> Result<(), ApplyError> {
    let c = &mut deck.chutes;
    let triggered = match chute {
        Some(ChuteId::Drogue) => {
            (c.drogue_trigger != DeployTrigger::Schedule).then_some(&mut c.drogue_trigger_delay_s)
        }
        Some(ChuteId::Main) => {
            (c.main_trigger != DeployTrigger::Schedule).then_some(&mut c.main_trigger_delay_s)
        }
        _ => None,
    };
    if let Some(delay) = triggered {
        *delay = Some((delay.unwrap_or(0.0) + d).max(0.0));
        return Ok(());
    }
    let kind = match chute {
        Some(ChuteId::Drogue) => PhaseKind::Drogue,
        Some(ChuteId::Main) => PhaseKind::Main,
        Some(ChuteId::PreIgnition) => PhaseKind::PreIgnitionChute,
        None => return Err(ApplyError::NoChute),
    };
    let c = chute_mut(deck, chute)?;
    if let Some(t) = c.deploy_time_s.as_mut() {
        *t += d;
        return Ok(());
    }
    let enabled: Vec<PhaseId> = PhaseId::all().filter(|&p| deck.phase(p).enabled).collect();
    let Some(pos) = enabled.iter().position(|p| p.kind() == kind) else {
        return Ok(()); // the chute never opens: nothing to delay
    };
    if let Some(&before) = pos.checked_sub(1).and_then(|j| enabled.get(j)) {
        lengthen(deck, before, d);
    }
    if pos + 1 < enabled.len() {
        lengthen(deck, enabled[pos], -d);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;
    use crate::dispersion::uncertainty::Uncertainty;

    fn one(parameter: Parameter, sigma: f64) -> Uncertainties {
        Uncertainties {
            uncertainty: vec![Uncertainty {
                parameter,
                sigma,
                distribution: Distribution::Normal,
                stage: None,
                chute: if parameter.per_chute() {
                    Some(ChuteId::Drogue)
                } else {
                    None
                },
            }],
        }
    }

    #[test]
    fn draws_depend_on_seed_and_index_only() {
        let m = one(Parameter::Azimuth, 1.0);
        assert_eq!(draw(&m, 7, 12), draw(&m, 7, 12));
        assert_ne!(draw(&m, 7, 12), draw(&m, 7, 13));
        assert_ne!(draw(&m, 7, 12), draw(&m, 8, 12));
    }

    #[test]
    fn normal_and_uniform_draws_have_the_given_sigma() {
        for dist in [Distribution::Normal, Distribution::Uniform] {
            let mut m = one(Parameter::Azimuth, 2.0);
            m.uncertainty[0].distribution = dist;
            let n = 20_000;
            let xs: Vec<f64> = (0..n).map(|i| draw(&m, 1, i)[0]).collect();
            let mean = xs.iter().sum::<f64>() / n as f64;
            let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
            // Standard error of the sd ≈ σ/√(2n) = 0.01: 5 of them.
            assert!(
                mean.abs() < 0.05 && (sd - 2.0).abs() < 0.05,
                "{dist:?}: {mean} {sd}"
            );
            if dist == Distribution::Uniform {
                let bound = 2.0 * 3f64.sqrt();
                assert!(xs.iter().all(|x| x.abs() <= bound));
            }
        }
    }

    #[test]
    fn a_zero_delta_leaves_the_deck_unchanged_and_others_change_it() {
        let deck = manual_single_stage();
        for p in Parameter::ALL {
            let m = one(p, 1.0);
            assert_eq!(apply(&deck, &m, &[0.0]).unwrap(), deck, "{p:?}");
        }
        let m = one(Parameter::BurnTimeScale, 0.1);
        let v = apply(&deck, &m, &[0.1]).unwrap();
        let last = |d: &Deck| d.stages[0].thrust.last().unwrap().time_s;
        assert!((last(&v) - 1.1 * last(&deck)).abs() < 1e-12);
        // Impulse kept: every segment's area is unchanged.
        let impulse = |d: &Deck| {
            d.stages[0]
                .thrust
                .windows(2)
                .map(|w| 0.5 * (w[0].thrust_lbf + w[1].thrust_lbf) * (w[1].time_s - w[0].time_s))
                .sum::<f64>()
        };
        assert!((impulse(&v) / impulse(&deck) - 1.0).abs() < 1e-12);
        assert!((v.phases[3].duration_s - 1.1 * deck.phases[3].duration_s).abs() < 1e-12);
        // A drogue delay of 2 s: the coast is 2 s longer, the drogue phase 2 s shorter.
        let m = one(Parameter::DeploymentDelay, 1.0);
        let v = apply(&deck, &m, &[2.0]).unwrap();
        assert_eq!(v.phases[4].duration_s, deck.phases[4].duration_s + 2.0);
        assert_eq!(v.phases[11].duration_s, deck.phases[11].duration_s - 2.0);
    }

    #[test]
    fn wind_direction_turns_the_vector_clockwise() {
        let mut deck = manual_single_stage();
        deck.wind.profile.push(crate::deck::WindPoint {
            altitude_agl_ft: 0.0,
            north_fps: 10.0,
            east_fps: 0.0,
        });
        let v = apply(&deck, &one(Parameter::WindDirection, 1.0), &[90.0]).unwrap();
        let p = v.wind.profile[0];
        assert!(p.north_fps.abs() < 1e-12 && (p.east_fps - 10.0).abs() < 1e-12);
    }

    #[test]
    fn a_delay_of_a_triggered_chute_is_counted_after_its_trigger_and_never_below_zero() {
        let mut deck = manual_single_stage();
        deck.chutes.drogue_trigger = DeployTrigger::Apogee;
        let m = one(Parameter::DeploymentDelay, 1.0);
        let later = apply(&deck, &m, &[1.5]).unwrap();
        assert_eq!(later.chutes.drogue_trigger_delay_s, Some(1.5));
        // The schedule is left alone: the trigger, not the phase table, opens the chute.
        assert_eq!(later.phases, deck.phases);
        deck.chutes.drogue_trigger_delay_s = Some(1.0);
        let v = apply(&deck, &m, &[0.5]).unwrap();
        assert_eq!(v.chutes.drogue_trigger_delay_s, Some(1.5));
        let v = apply(&deck, &m, &[-3.0]).unwrap();
        assert_eq!(v.chutes.drogue_trigger_delay_s, Some(0.0));
    }
}
