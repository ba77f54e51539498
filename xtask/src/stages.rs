//! The wall-clock time of each stage of `cargo xtask test`, printed at its end and when a
//! stage fails, so that a CI log says where a cold run's time went.

use std::time::{Duration, Instant};

use anyhow::Result;

#[derive(Debug)]
pub struct Stages {
    start: Instant,
    done: Vec<(&'static str, Duration)>,
}

impl Stages {
    pub fn new() -> Self {
        Self {
            start: Instant::now(),
            done: Vec::new(),
        }
    }

    /// Runs one stage and keeps its time; a failed stage prints the times so far.
    pub fn run<T>(&mut self, name: &'static str, stage: impl FnOnce() -> Result<T>) -> Result<T> {
        let started = Instant::now();
        let outcome = stage();
        self.done.push((name, started.elapsed()));
        if outcome.is_err() {
            eprintln!("{}", self.table());
        }
        outcome
    }

    /// One line per stage, in minutes, then the total since [`Self::new`].
    pub fn table(&self) -> String {
        let mut out = String::from("stage times (wall clock):\n");
        for (name, took) in &self.done {
            out.push_str(&format!("  {name:<48} {:>6.1} min\n", minutes(*took)));
        }
        out.push_str(&format!(
            "  {:<48} {:>6.1} min",
            "total",
            minutes(self.start.elapsed())
        ));
        out
    }
}

fn minutes(d: Duration) -> f64 {
    d.as_secs_f64() / 60.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stage_is_listed_with_its_time_even_a_failed_one() {
        let mut stages = Stages::new();
        stages.run("fmt", || Ok(())).unwrap();
        assert!(
            stages
                .run("clippy", || -> Result<()> { anyhow::bail!("lint") })
                .is_err()
        );
        let table = stages.table();
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines.len(), 4, "{table}");
        assert!(lines[1].trim_start().starts_with("fmt") && lines[1].ends_with(" min"));
        assert!(lines[2].trim_start().starts_with("clippy"));
        assert!(lines[3].trim_start().starts_with("total"));
    }
}
