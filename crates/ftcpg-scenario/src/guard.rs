//! Which leg FT-CPG guards with the loaded models, and installing a server's models.

use ftcpg_control::{FtCpg, FtCpgOptions, LegStateSource};
use ftcpg_cpg::CpgParams;
use ftcpg_robot::{Leg, LegState};

use crate::format::{Input, ModelRole};
use crate::model_ref::{FaultScope, ModelRef};
use crate::session::{Active, Session};
use crate::settings::ControllerChoice;

impl Session {
    /// The leg the running FT-CPG guards: its models' leg, or mirrored the other side's; with
    /// models for any leg (which guard them all) the leg ẑ names.
    pub fn guarded_leg(&self) -> Option<Leg> {
        match &self.controller {
            Active::FtCpg(c) => Some(c.leg()),
            _ => None,
        }
    }

    /// The legs FT-CPG can be set to guard with the loaded models of one leg: theirs, and
    /// through the sagittal mirror the same leg on the other side. `None` without models, and
    /// for models of any leg, which guard every leg at once.
    pub fn guardable_legs(&self) -> Option<[Leg; 2]> {
        match self.models.ft_cpg_scope()? {
            FaultScope::Leg(l) => Some([l, l.mirror()]),
            FaultScope::AnyLeg => None,
        }
    }

    /// Which leg FT-CPG guards; a running FT-CPG restarts its CPG, the robot walks on. Models
    /// of any leg guard them all: there is nothing to set, and the error says so.
    pub fn set_guarded_leg(&mut self, leg: Leg) -> Result<(), String> {
        self.input(Input::Guard { leg })
    }

    pub(crate) fn guard(&mut self, leg: Leg) -> Result<(), String> {
        if self.models.ft_cpg_scope() == Some(FaultScope::AnyLeg) {
            return Err(format!(
                "the FT-CPG models are for any leg: they guard {leg} and every other leg at once"
            ));
        }
        let [trained, mirror] = self
            .guardable_legs()
            .ok_or("FT-CPG's models are not loaded")?;
        if leg != trained && leg != mirror {
            return Err(format!(
                "the FT-CPG models are for {trained}: they guard {trained} and, mirrored, \
                 {mirror} — not {leg}"
            ));
        }
        let before = self.guard_mirrored;
        self.guard_mirrored = leg == mirror;
        // Rebuilding would restart the CPG and forget the discriminator's history.
        if self.choice() == ControllerChoice::FtCpg
            && self.guard_mirrored != before
            && let Err(e) = self.build_controller(ControllerChoice::FtCpg)
        {
            self.guard_mirrored = before;
            return Err(e);
        }
        Ok(())
    }

    /// FT-CPG's ẑ and the discriminator's probabilities per joint (hip, thigh, calf ×
    /// healthy / locked / power loss), when FT-CPG drives.
    pub fn leg_estimate(&self) -> Option<(LegState, [[f32; 3]; 3])> {
        match &self.controller {
            Active::FtCpg(c) => Some(c.estimate()),
            _ => None,
        }
    }

    /// FT-CPG with the loaded models: of one leg (mirrored when it guards the other side's),
    /// or of any leg.
    pub(crate) fn ft_cpg(&self) -> Result<Active, String> {
        let missing = "FT-CPG needs a healthy policy, and a fault policy and a discriminator of the same leg or both of any leg (see the README)";
        let m = &self.models;
        let (leg, mirrored) = match m.ft_cpg_scope().ok_or(missing)? {
            FaultScope::Leg(trained) if self.guard_mirrored => (trained.mirror(), true),
            FaultScope::Leg(trained) => (trained, false),
            // It shows the leg its ẑ names; FL until then.
            FaultScope::AnyLeg => (Leg::FrontLeft, false),
        };
        let (healthy, fault, discriminator) = match (&m.healthy, &m.fault, &m.discriminator) {
            (Some(h), Some((_, f)), Some((_, d))) => (h.clone(), f.clone(), d.clone()),
            _ => return Err(missing.into()),
        };
        let controller = FtCpg::new(
            healthy,
            fault,
            LegStateSource::Discriminator(discriminator),
            leg,
            FtCpgOptions {
                mirrored,
                ..FtCpgOptions::default()
            },
            CpgParams::default(),
            self.spec(),
        )
        .map_err(|e| e.to_string())?;
        Ok(Active::FtCpg(Box::new(controller)))
    }

    /// Puts a model (NNEF bytes from the server) in place and drives with it: a healthy policy
    /// under the healthy controller (or FT-CPG when that runs), a fault policy or discriminator
    /// under FT-CPG once both are of one leg (or both of any leg). The robot keeps its state.
    pub(crate) fn put_model(
        &mut self,
        role: ModelRole,
        bytes: &[u8],
        name: &str,
        model: ModelRef,
    ) -> Result<String, String> {
        let guardable = self.guardable_legs();
        self.models.install(role, bytes, name, model)?;
        if self.guardable_legs() != guardable {
            // Models of another leg guard their own leg first.
            self.guard_mirrored = false;
        }
        let ft_cpg = self.models.has_ft_cpg();
        let choice = match role {
            ModelRole::Healthy if self.choice() == ControllerChoice::FtCpg && ft_cpg => {
                ControllerChoice::FtCpg
            }
            ModelRole::Healthy => ControllerChoice::Healthy,
            ModelRole::Fault(_) | ModelRole::Discriminator(_) if ft_cpg => ControllerChoice::FtCpg,
            ModelRole::Fault(scope) | ModelRole::Discriminator(scope) => {
                return Ok(format!(
                    "{name} loaded; FT-CPG waits for the other {scope} model (fault policy and discriminator must be of one leg, or both of any leg)"
                ));
            }
        };
        self.build_controller(choice)?;
        Ok(format!("{name} loaded; driving with {}", choice.label()))
    }
}
