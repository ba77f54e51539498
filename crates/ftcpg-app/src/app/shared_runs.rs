//! Runs that come from outside the page: a shared link, a dropped or opened scenario file,
//! replayed from their start; what cannot be replayed leaves the playground as it was.

use eframe::egui;
use ftcpg_env::VelocityCommand;
use ftcpg_scenario::{Scenario, ScenarioError, Session};

use super::PlaygroundApp;
use crate::models::PageModels;

impl PlaygroundApp {
    /// A scenario file dropped on the page replays.
    pub(super) fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        for file in dropped {
            // The browser reads a file asynchronously: its bytes come back as a hook request.
            #[cfg(target_arch = "wasm32")]
            crate::web::browser::read_dropped_file(file, self.hook.clone());
            #[cfg(not(target_arch = "wasm32"))]
            match file.bytes() {
                Ok(bytes) => self.open_scenario_file(&bytes),
                Err(e) => {
                    self.playground.message = Some(format!("{}: {e}", file.path().display()));
                }
            }
        }
    }

    /// Replays a shared link's run from its start; a link that cannot be read or names a
    /// model this page lacks leaves the playground as it was, and the message says why.
    pub fn open_link(&mut self, link: &str) {
        self.open_scenario(ftcpg_scenario::link::decode(link));
    }

    /// Replays a scenario file's run (dropped on the page, or opened natively).
    pub fn open_scenario_file(&mut self, json: &[u8]) {
        let text = String::from_utf8_lossy(json);
        self.open_scenario(Scenario::from_json(&text));
    }

    fn open_scenario(&mut self, scenario: Result<Scenario, ScenarioError>) {
        self.panels.share.fallback = None;
        let scenario = match scenario {
            Ok(scenario) => scenario,
            Err(e) => {
                self.playground.message = Some(format!("{e}; the playground runs on as it was"));
                return;
            }
        };
        match Session::replay(&scenario, &PageModels(Some(&self.playground))) {
            Ok(session) => self.begin_replay(
                session,
                "replaying a shared run; a key, click or button takes over",
            ),
            Err(e @ ScenarioError::Model { .. }) => {
                self.playground.message = Some(format!(
                    "{e}; the playground runs on as it was (Share offers the run with the \
                     bundled models instead)"
                ));
                self.panels.share.fallback = Some(scenario);
            }
            Err(e) => {
                self.playground.message = Some(format!("{e}; the playground runs on as it was"));
            }
        }
    }

    /// Replays the inputs of the link that named a model the page lacks with the bundled
    /// models in place of the ones it named: a different run, which the message says.
    pub fn replay_with_bundled_models(&mut self) {
        let Some(mut scenario) = self.panels.share.fallback.take() else {
            return;
        };
        scenario.models = crate::models::bundled().refs;
        match Session::replay(&scenario, &PageModels(Some(&self.playground))) {
            Ok(session) => self.begin_replay(
                session,
                "replaying the shared inputs with the bundled models: not the shared run, so \
                 its digest may differ",
            ),
            Err(e) => {
                self.playground.message = Some(format!("{e}; the playground runs on as it was"));
            }
        }
    }

    fn begin_replay(&mut self, session: Session, message: &str) {
        self.playground.begin_replay(session);
        self.steered = VelocityCommand::default();
        self.terrain_changed();
        self.playground.message = Some(message.into());
    }
}
