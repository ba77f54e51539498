//! `ftcpg serve` as a child process on a free port, for the browser tests and the benchmarks:
//! started with a fresh data folder and the repository's models and configs, stopped on drop.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};

use anyhow::{Context, Result, bail};

use crate::tasks::root;

pub struct ServeProcess {
    child: Child,
    /// `127.0.0.1:port`.
    pub addr: String,
}

impl ServeProcess {
    /// Runs `binary serve --port 0 --data-dir <data> …` with `extra` arguments added and waits
    /// for the line that gives its address.
    pub fn start(binary: &Path, data: &Path, extra: &[&str]) -> Result<Self> {
        let _ = std::fs::remove_dir_all(data);
        let mut child = Command::new(binary)
            .args(["serve", "--port", "0"])
            .args(extra)
            .arg("--data-dir")
            .arg(data)
            .arg("--models-dir")
            .arg(root().join("models"))
            .arg("--configs-dir")
            .arg(root().join("configs"))
            .stdout(Stdio::piped())
            .spawn()
            .with_context(|| format!("cannot start {} serve", binary.display()))?;
        let mut lines = BufReader::new(child.stdout.take().context("piped stdout")?).lines();
        let addr = loop {
            let Some(line) = lines.next() else {
                let _ = child.kill();
                bail!("ftcpg serve exited before printing its address");
            };
            if let Some(url) = line?.strip_prefix("ftcpg serve: listening on http://") {
                break url.trim_end_matches('/').to_owned();
            }
        };
        // Keep reading, so that a chatty server never blocks on a full pipe.
        std::thread::spawn(move || for _ in lines {});
        Ok(Self { child, addr })
    }

    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }
}

impl Drop for ServeProcess {
    /// SIGTERM, so that the server stops its jobs' trainers with it; SIGKILL if it has not
    /// exited within a minute.
    fn drop(&mut self) {
        let pid = self.child.id().to_string();
        let _ = Command::new("kill").args(["-TERM", &pid]).status();
        let start = std::time::Instant::now();
        while start.elapsed() < std::time::Duration::from_secs(60) {
            if !matches!(self.child.try_wait(), Ok(None)) {
                return;
            }
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
