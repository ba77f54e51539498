//! What `window.ftcpg.state()` reports: the app's state as the test hook's [`Snapshot`].

use ftcpg_robot::JointId;

use crate::app::PlaygroundApp;
use crate::hook::{JobSnapshot, JointSnapshot, ReplaySnapshot, Snapshot, SuddenSnapshot};

impl PlaygroundApp {
    /// What `window.ftcpg.state()` reports this frame.
    pub fn snapshot(&self, fps: f32) -> Snapshot {
        let app = self;
        let p = &app.playground;
        let s = p.sim().sensors();
        let health = p.sim().health();
        let screen = app.joint_screen_positions();
        let picks = app.pick_scene();
        // One lock, released before the snapshot is built: a guard held as a temporary inside
        // the struct literal would be held across a second lock (a panic in wasm's
        // single-threaded Mutex, a deadlock natively).
        let (server_message, server_models, job) = {
            let server = crate::server_client::lock(&app.server.shared);
            let online = server.connection == crate::server_client::Connection::Online;
            (
                server.message.clone(),
                online.then_some(server.models.len()),
                server
                    .job
                    .as_ref()
                    .map(|j| JobSnapshot::of(j, &server.models)),
            )
        };
        Snapshot {
            frames: app.frames(),
            fps,
            frame_cpu_ms: None,
            frame_parts_ms: Default::default(),
            steps_between_frames: 0,
            time: s.time,
            paused: p.paused,
            controller: p.choice().label().to_owned(),
            base_position: s.base_position,
            yaw: s.yaw(),
            fallen: s.fallen(),
            command: p.command().to_array(),
            leg_estimate: p.leg_estimate().map(|(z, _)| z.to_string()),
            guarded_leg: p.guarded_leg().map(|l| l.to_string()),
            model_names: {
                let n = &p.models().names;
                [n.healthy.clone(), n.fault.clone(), n.discriminator.clone()]
            },
            server_message,
            server_models,
            job,
            tick_cost: app.tick_cost.clone(),
            hovered: app.hovered().map(|id| id.to_string()),
            joints: JointId::all()
                .zip(screen)
                .map(|(id, screen)| JointSnapshot {
                    name: id.to_string(),
                    health: JointSnapshot::health_name(health.joint(id)),
                    visible: screen.is_some_and(|[x, y]| {
                        picks.pick(&app.ray_at(eframe::egui::pos2(x, y))) == Some(id)
                    }),
                    screen,
                })
                .collect(),
            sudden: p.sudden_fault().map(SuddenSnapshot::of),
            replay: p.replay_status().map(|r| ReplaySnapshot {
                done: r.done,
                interrupted: r.interrupted,
                step: p.sim().steps(),
                steps: r.steps,
                digest: r.digest.map(|d| format!("{d:#018x}")),
            }),
            message: p.message.clone(),
            bundled_fallback: app.panels.share.fallback.is_some(),
            physics: p.physics(),
            view_rect: {
                let r = app.view_rect();
                [r.left(), r.top(), r.right(), r.bottom()]
            },
            narrow: app.narrow(),
        }
    }
}
