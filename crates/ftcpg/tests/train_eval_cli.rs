//! `ftcpg train`, `export` and `eval` reject bad input with one clear line.

use std::process::Command;

fn ftcpg(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ftcpg"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn bad_configs_models_and_states_are_named() {
    let dir = std::env::temp_dir().join(format!("ftcpg-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[ppo]\nlearnin_rate = 0.1\n").unwrap();
    let corrupt = dir.join("model");
    std::fs::create_dir_all(&corrupt).unwrap();
    std::fs::write(corrupt.join("policy.nnef.tar"), b"garbage").unwrap();
    for (args, needle) in [
        (
            vec!["train", "--config", bad.to_str().unwrap()],
            "learnin_rate",
        ),
        (
            vec!["train", "--config", "/nonexistent/x.toml"],
            "/nonexistent/x.toml",
        ),
        (
            vec!["train", "--resume", dir.to_str().unwrap()],
            "checkpoint",
        ),
        (
            vec![
                "export",
                "--run",
                dir.to_str().unwrap(),
                "--out",
                dir.join("o").to_str().unwrap(),
            ],
            "checkpoint",
        ),
        (vec!["eval", "--controller", "healthy"], "--model"),
        (
            vec![
                "eval",
                "--controller",
                "healthy",
                "--model",
                corrupt.to_str().unwrap(),
            ],
            "bad model",
        ),
        (
            vec!["eval", "--controller", "open-loop", "--states", "9"],
            "9",
        ),
        (
            vec!["eval", "--controller", "open-loop", "--robots", "0"],
            "0",
        ),
    ] {
        let (code, err) = ftcpg(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
    let (code, out) = {
        let o = Command::new(env!("CARGO_BIN_EXE_ftcpg"))
            .args([
                "eval",
                "--controller",
                "open-loop",
                "--robots",
                "2",
                "--json",
            ])
            .output()
            .unwrap();
        (
            o.status.code().unwrap(),
            String::from_utf8(o.stdout).unwrap(),
        )
    };
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(v["robots_per_state"], 2);
    std::fs::remove_dir_all(&dir).unwrap();
}
