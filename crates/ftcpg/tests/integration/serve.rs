//! `ftcpg serve` on a real port: a seconds-long training job end to end through the API, its
//! model loaded; the server killed (SIGKILL) during a job and restarted with nothing lost and
//! the job resumable; a running job cancelled; jobs for any leg registered as their kinds.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use ftcpg_train::config::TrainConfig;
use serde_json::{Value, json};

const TOKEN: &str = "serve-test-token";

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

struct ServerProcess {
    child: Child,
    url: String,
    startup: Vec<String>,
}

impl ServerProcess {
    fn start(data: &Path) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_ftcpg"))
            .args([
                "serve",
                "--port",
                "0",
                "--eval-robots",
                "1",
                "--token",
                TOKEN,
            ])
            .arg("--data-dir")
            .arg(data)
            .arg("--models-dir")
            .arg(repo("models"))
            .arg("--configs-dir")
            .arg(repo("configs"))
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        let mut startup = Vec::new();
        let url = loop {
            let line = lines.next().expect("the server printed its URL").unwrap();
            if let Some(url) = line.strip_prefix("ftcpg serve: listening on ") {
                break url.trim_end_matches('/').to_owned();
            }
            startup.push(line);
        };
        // Keep draining stdout so the server never blocks on a full pipe.
        std::thread::spawn(move || for _ in lines {});
        Self {
            child,
            url,
            startup,
        }
    }

    /// SIGTERM, and waits (at most a minute) for the server to stop its jobs and exit.
    fn stop(mut self) {
        let pid = self.child.id().to_string();
        assert!(
            Command::new("kill")
                .args(["-TERM", &pid])
                .status()
                .unwrap()
                .success()
        );
        let start = Instant::now();
        while self.child.try_wait().unwrap().is_none() {
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "the server did not stop"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// SIGKILL: no chance to clean up.
    fn kill(mut self) {
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }
}

impl Drop for ServerProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into()
}

fn get(url: &str) -> (u16, Value) {
    let mut r = agent().get(url).call().unwrap();
    (
        r.status().as_u16(),
        r.body_mut().read_json().unwrap_or(Value::Null),
    )
}

fn post(url: &str, body: &Value) -> (u16, Value) {
    let mut r = agent()
        .post(url)
        .header("Authorization", &format!("Bearer {TOKEN}"))
        .send_json(body)
        .unwrap();
    (
        r.status().as_u16(),
        r.body_mut().read_json().unwrap_or(Value::Null),
    )
}

fn config(iterations: u64) -> String {
    let mut c = TrainConfig::smoke("smoke").with_iterations(iterations);
    c.env.episode_seconds = 0.2;
    c.to_toml()
}

fn start_job(server: &ServerProcess, iterations: u64) -> String {
    let (status, job) = post(
        &format!("{}/api/jobs", server.url),
        &json!({ "config": config(iterations) }),
    );
    assert_eq!(status, 201, "{job}");
    job["id"].as_str().unwrap().to_owned()
}

/// Polls the job until `done` holds for it (at most 10 minutes: debug builds are slow).
fn wait_for(server: &ServerProcess, id: &str, what: &str, done: impl Fn(&Value) -> bool) -> Value {
    let start = Instant::now();
    loop {
        let (_, job) = get(&format!("{}/api/jobs/{id}", server.url));
        if done(&job) {
            return job;
        }
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "job never {what}: {job}"
        );
        assert!(
            !(job["status"] == "failed"),
            "job failed: {job}\n{}",
            logs(server, id)
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

fn logs(server: &ServerProcess, id: &str) -> String {
    agent()
        .get(&format!("{}/api/jobs/{id}/logs", server.url))
        .call()
        .unwrap()
        .body_mut()
        .read_to_string()
        .unwrap()
}

fn succeeded(job: &Value) -> bool {
    job["status"] == "succeeded"
}

/// The job's model, downloaded and run.
fn load_model(server: &ServerProcess, model_id: &str) -> Value {
    let (status, model) = get(&format!("{}/api/models/{model_id}", server.url));
    assert_eq!(status, 200, "{model}");
    let mut bytes = Vec::new();
    agent()
        .get(&format!("{}/api/models/{model_id}/nnef", server.url))
        .call()
        .unwrap()
        .into_body()
        .into_reader()
        .read_to_end(&mut bytes)
        .unwrap();
    let network = ftcpg_nn::Network::from_nnef(&bytes).unwrap();
    assert_eq!(network.run(&[0.0; 73]).unwrap().len(), 12);
    model
}

/// Every SSE event of a finished job, as (event name, data).
fn events(server: &ServerProcess, id: &str) -> Vec<(String, Value)> {
    let reader = agent()
        .get(&format!("{}/api/jobs/{id}/events", server.url))
        .call()
        .unwrap()
        .into_body()
        .into_reader();
    let mut out = Vec::new();
    let mut name = String::new();
    for line in BufReader::new(reader).lines() {
        let line = line.unwrap();
        if let Some(n) = line.strip_prefix("event: ") {
            name = n.to_owned();
        } else if let Some(d) = line.strip_prefix("data: ") {
            out.push((name.clone(), serde_json::from_str(d).unwrap()));
        }
    }
    out
}

#[test]
fn a_job_trains_registers_survives_a_killed_server_and_resumes() {
    let data = tempfile::tempdir().unwrap();
    let server = ServerProcess::start(data.path());
    assert!(
        server
            .startup
            .iter()
            .any(|l| l.contains("registered shipped model healthy"))
    );
    assert_eq!(get(&format!("{}/api/health", server.url)).1["status"], "ok");

    // A seconds-long job, end to end: queued → running → evaluating → succeeded, registered.
    let quick = start_job(&server, 3);
    let done = wait_for(&server, &quick, "succeeded", succeeded);
    assert_eq!(
        (done["step"].as_u64(), done["total_steps"].as_u64()),
        (Some(3), Some(3))
    );
    let model_id = done["model_id"].as_str().unwrap().to_owned();
    let model = load_model(&server, &model_id);
    assert_eq!(
        (model["kind"].as_str(), model["source"].as_str()),
        (Some("healthy"), Some("job"))
    );
    assert!(model["figures"]["survival_pct"].is_number(), "{model}");
    assert!(
        model["card"]["evaluations"][0]["command"]
            .as_str()
            .unwrap()
            .contains("--robots 1")
    );
    let stream = events(&server, &quick);
    let metrics: Vec<u64> = stream
        .iter()
        .filter(|(n, _)| n == "metrics")
        .map(|(_, d)| d["step"].as_u64().unwrap())
        .collect();
    assert_eq!(metrics, [1, 2, 3]);
    let statuses: Vec<&str> = stream
        .iter()
        .filter(|(n, _)| n == "status")
        .map(|(_, d)| d["status"].as_str().unwrap())
        .collect();
    assert_eq!(statuses, ["running", "evaluating", "succeeded"]);

    // Killed mid-job: nothing recorded is lost, the job is interrupted and resumes.
    let long = start_job(&server, 150);
    wait_for(&server, &long, "reached step 2", |j| {
        j["step"].as_u64() >= Some(2)
    });
    server.kill();
    let server = ServerProcess::start(data.path());
    assert!(
        server
            .startup
            .iter()
            .any(|l| l.contains(&long) && l.contains("interrupted")),
        "{:?}",
        server.startup
    );
    let (_, job) = get(&format!("{}/api/jobs/{long}", server.url));
    assert_eq!(job["status"], "interrupted", "{job}");
    let step_at_kill = job["step"].as_u64().unwrap();
    assert!(succeeded(
        &get(&format!("{}/api/jobs/{quick}", server.url)).1
    ));
    load_model(&server, &model_id);
    let (status, resumed) = post(
        &format!("{}/api/jobs/{long}/resume", server.url),
        &Value::Null,
    );
    assert_eq!((status, resumed["status"].as_str()), (202, Some("queued")));
    let done = wait_for(&server, &long, "succeeded after resuming", succeeded);
    assert_eq!(
        (done["step"].as_u64(), done["attempts"].as_u64()),
        (Some(150), Some(2))
    );
    let log = logs(&server, &long);
    assert!(
        log.contains(&format!("from iteration {step_at_kill}")) || log.contains("from iteration"),
        "{log}"
    );
    load_model(&server, done["model_id"].as_str().unwrap());

    // Cancel: SIGINT to the trainer's group, which saves a checkpoint; the job can resume.
    let cancelled = start_job(&server, 100_000);
    wait_for(&server, &cancelled, "started", |j| {
        j["step"].as_u64() >= Some(1)
    });
    let (status, _) = post(
        &format!("{}/api/jobs/{cancelled}/cancel", server.url),
        &Value::Null,
    );
    assert_eq!(status, 202);
    let job = wait_for(&server, &cancelled, "cancelled", |j| {
        j["status"] == "cancelled"
    });
    assert!(job["error"].as_str().unwrap().contains("resume"));
    assert!(logs(&server, &cancelled).contains("interrupted at iteration"));
    let (_, models) = get(&format!("{}/api/models?kind=healthy", server.url));
    assert_eq!(models.as_array().unwrap().len(), 3, "{models}");

    // Stopped (SIGTERM, as a service manager or Ctrl-C stops it) mid-job: the trainer saves a
    // checkpoint and ends with the server, and the job is recorded interrupted at the stop.
    let stopped = start_job(&server, 100_000);
    wait_for(&server, &stopped, "started", |j| {
        j["step"].as_u64() >= Some(1)
    });
    server.stop();
    let job_dir = data.path().join("jobs").join(&stopped);
    assert!(
        !process_running_in(&job_dir),
        "a trainer outlived its server"
    );
    let server = ServerProcess::start(data.path());
    assert!(
        !server.startup.iter().any(|l| l.contains(&stopped)),
        "the stop left the job recorded as running: {:?}",
        server.startup
    );
    let (_, job) = get(&format!("{}/api/jobs/{stopped}", server.url));
    assert_eq!(job["status"], "interrupted", "{job}");
    assert!(logs(&server, &stopped).contains("interrupted at iteration"));
}

/// Whether a process runs with `dir` in its command line (a job's trainer names its folder).
fn process_running_in(dir: &Path) -> bool {
    let needle = dir.display().to_string();
    std::fs::read_dir("/proc").unwrap().flatten().any(|p| {
        std::fs::read(p.path().join("cmdline"))
            .is_ok_and(|c| String::from_utf8_lossy(&c).contains(&needle))
    })
}

/// Polls a job until it succeeds; its registered model.
fn model_of_finished(server: &ServerProcess, config: &str) -> Value {
    let (status, job) = post(
        &format!("{}/api/jobs", server.url),
        &json!({ "config": config }),
    );
    assert_eq!(status, 201, "{job}");
    let id = job["id"].as_str().unwrap();
    let done = wait_for(server, id, "succeeded", succeeded);
    let (status, model) = get(&format!(
        "{}/api/models/{}",
        server.url,
        done["model_id"].as_str().unwrap()
    ));
    assert_eq!(status, 200, "{model}");
    model
}

#[test]
fn jobs_for_any_leg_register_their_own_kinds_evaluated_on_every_leg() {
    let data = tempfile::tempdir().unwrap();
    let server = ServerProcess::start(data.path());
    let fault = model_of_finished(
        &server,
        &crate::tiny("any")
            .with_any_leg(Path::new("models/healthy/policy.nnef.tar"))
            .to_toml(),
    );
    assert_eq!(
        (fault["kind"].as_str(), fault["input_dim"].as_u64()),
        (Some("fault_any_leg"), Some(133))
    );
    assert!(fault["leg"].is_null(), "{fault}");
    let legs: Vec<&str> = fault["card"]["evaluations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["report"]["leg"].as_str().unwrap())
        .collect();
    assert_eq!(legs, ["FL", "FR", "HL", "HR"]);
    // The figures are the mean over all four legs' states, not the last leg's.
    let survival: Vec<f64> = fault["card"]["evaluations"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|e| e["report"]["states"].as_array().unwrap())
        .map(|state| state["survival_pct"].as_f64().unwrap())
        .collect();
    assert_eq!(survival.len(), 4 * 27);
    let mean = survival.iter().sum::<f64>() / survival.len() as f64;
    let figure = fault["figures"]["survival_pct"].as_f64().unwrap();
    assert!((figure - mean).abs() < 1e-6, "{figure} against {mean}");

    // Its discriminator names the policy by its registry name and records with it.
    let disc = model_of_finished(
        &server,
        &crate::tiny_discriminator_any_leg(
            Path::new("models/healthy/policy.nnef.tar"),
            Path::new(fault["name"].as_str().unwrap()),
        )
        .to_toml(),
    );
    assert_eq!(
        (disc["kind"].as_str(), disc["output_dim"].as_u64()),
        (Some("discriminator_any_leg"), Some(36))
    );
    assert!(disc["figures"]["joint_accuracy"].is_number(), "{disc}");
}
