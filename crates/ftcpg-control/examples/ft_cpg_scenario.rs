//! Prints the pinned FT-CPG scenario's digest with the shipped FL models and fails when it
//! differs from the pinned one; built for wasm32-wasip1 by `cargo xtask test` to compare wasm
//! with native.

use ftcpg_control::reference::{FT_CPG_DIGEST, ft_cpg_digest};

fn main() {
    let (digest, estimate) = ft_cpg_digest(
        include_bytes!("../../../models/healthy/policy.nnef.tar"),
        include_bytes!("../../../models/fault_FL/policy.nnef.tar"),
        include_bytes!("../../../models/discriminator_FL/policy.nnef.tar"),
    )
    .expect("the shipped models load");
    println!("{digest:016x} (leg state estimate {estimate})");
    if digest != FT_CPG_DIGEST {
        eprintln!("FT-CPG digest {digest:016x} differs from the pinned {FT_CPG_DIGEST:016x}");
        std::process::exit(1);
    }
}
