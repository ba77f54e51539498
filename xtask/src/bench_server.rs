//! `cargo xtask bench-server`: the server under load on loopback while a training job runs —
//! wrk on the model listing and a model download against `/api/health` as the baseline of the
//! same minute, and 50 SSE subscribers to one job, each checked to have every event.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::process::Command;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};

use crate::serve_process::ServeProcess;
use crate::tasks::{output, root, run};

const TOKEN: &str = "bench-token";
const SUBSCRIBERS: usize = 50;

fn start_server(data: &std::path::Path) -> Result<ServeProcess> {
    let binary = root().join("target/release/ftcpg");
    let options = ["--max-jobs", "2", "--eval-robots", "1", "--token", TOKEN];
    ServeProcess::start(&binary, data, &options)
}

/// One HTTP/1.1 request with `Connection: close`; returns the raw response.
fn request(addr: &str, method: &str, path: &str, body: &str) -> Result<String> {
    let mut stream = TcpStream::connect(addr)?;
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nAuthorization: Bearer {TOKEN}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )?;
    let mut text = String::new();
    stream.read_to_string(&mut text)?;
    Ok(text)
}

fn json_field(response: &str, key: &str) -> Option<String> {
    let body = response.split("\r\n\r\n").nth(1)?;
    let v: serde_json::Value = serde_json::from_str(body).ok()?;
    match &v[key] {
        serde_json::Value::String(s) => Some(s.clone()),
        other => Some(other.to_string()),
    }
}

fn start_job(addr: &str, iterations: u32) -> Result<String> {
    let config = format!(
        "[run]\nname = \"bench\"\nnum_envs = 8\niterations = {iterations}\ncheckpoint_every = 10\n[ppo]\nhidden = [32]\nsteps_per_env = 8\n[env]\nepisode_seconds = 1.0\n"
    );
    let body = serde_json::json!({ "config": config }).to_string();
    let answer = request(addr, "POST", "/api/jobs", &body)?;
    json_field(&answer, "id").with_context(|| format!("the job was refused: {answer}"))
}

/// wrk's requests/s and p50/p99 latency in ms.
fn wrk(url: &str) -> Result<(f64, f64, f64)> {
    let text = output("wrk", &["-t2", "-c32", "-d10s", "--latency", url])?;
    let rate = text
        .lines()
        .find_map(|l| l.strip_prefix("Requests/sec:"))
        .and_then(|v| v.trim().parse::<f64>().ok())
        .with_context(|| format!("no Requests/sec in wrk's output:\n{text}"))?;
    let percentile = |p: &str| -> Result<f64> {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(p))
            .with_context(|| format!("no {p} line in wrk's output"))?;
        let value = line.split_whitespace().nth(1).context("latency value")?;
        let (number, unit) = value.split_at(
            value
                .find(|c: char| c.is_alphabetic())
                .unwrap_or(value.len()),
        );
        let n: f64 = number.parse()?;
        Ok(match unit {
            "us" => n / 1000.0,
            "s" => n * 1000.0,
            _ => n,
        })
    };
    Ok((rate, percentile("50%")?, percentile("99%")?))
}

/// Subscribes to a job's events until its stream ends; returns (metrics, status) counts.
fn subscribe(addr: &str, id: &str) -> Result<(usize, usize)> {
    let mut stream = TcpStream::connect(addr)?;
    stream.set_read_timeout(Some(Duration::from_secs(300)))?;
    write!(
        stream,
        "GET /api/jobs/{id}/events HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )?;
    let mut text = String::new();
    stream.read_to_string(&mut text)?;
    Ok((
        text.matches("event: metrics").count(),
        text.matches("event: status").count(),
    ))
}

pub fn bench_server() -> Result<()> {
    if output("wrk", &["--version"]).is_err() && Command::new("wrk").arg("-v").output().is_err() {
        bail!("wrk is missing (apt-get install wrk)");
    }
    run("cargo", &["build", "--release", "-p", "ftcpg"])?;
    let data = root().join("target/bench-server-data");
    let server = start_server(&data)?;
    let addr = server.addr.clone();
    let busy = start_job(&addr, 100_000)?;
    // Let the trainer take its share of the cores before measuring.
    std::thread::sleep(Duration::from_secs(5));
    let models = request(&addr, "GET", "/api/models", "")?;
    let model = models
        .split("\"id\":\"")
        .nth(1)
        .and_then(|rest| rest.split('"').next())
        .context("no model listed")?
        .to_owned();
    println!(
        "one training job running ({busy}); wrk -t2 -c32 -d10s on loopback, 2 cores shared with it"
    );
    let health = wrk(&format!("http://{addr}/api/health"))?;
    let listing = wrk(&format!("http://{addr}/api/models"))?;
    let download = wrk(&format!("http://{addr}/api/models/{model}/nnef"))?;
    for (name, (rate, p50, p99)) in [
        ("GET /api/health (baseline)", health),
        ("GET /api/models", listing),
        ("GET /api/models/{id}/nnef", download),
    ] {
        println!(
            "{name:28} {rate:9.0} req/s  p50 {p50:6.2} ms  p99 {p99:6.2} ms  ({:.2} × baseline throughput)",
            rate / health.0
        );
    }

    let iterations = 40;
    let job = start_job(&addr, iterations)?;
    let started = Instant::now();
    let handles: Vec<_> = (0..SUBSCRIBERS)
        .map(|_| {
            let (addr, job) = (addr.clone(), job.clone());
            std::thread::spawn(move || subscribe(&addr, &job))
        })
        .collect();
    let counts: Vec<(usize, usize)> = handles
        .into_iter()
        .map(|h| h.join().expect("subscriber thread"))
        .collect::<Result<_>>()?;
    let expected_metrics = iterations as usize;
    let complete = counts
        .iter()
        .filter(|(m, s)| *m == expected_metrics && *s >= 3)
        .count();
    println!(
        "{SUBSCRIBERS} SSE subscribers to one {iterations}-iteration job ({:.0} s): {complete} got all {expected_metrics} metrics events and every status change; counts {:?}",
        started.elapsed().as_secs_f64(),
        counts
            .iter()
            .map(|c| c.0)
            .collect::<std::collections::BTreeSet<_>>()
    );
    let _ = request(&addr, "POST", &format!("/api/jobs/{busy}/cancel"), "");
    if complete != SUBSCRIBERS {
        bail!("{} subscribers missed events", SUBSCRIBERS - complete);
    }
    Ok(())
}
