# Sourced by the screens: `ev FAULT_MODEL OUT.json ARGS…` runs HR's FT-CPG with the shipped
# discriminator's ẑ on validation robots (--seed 0) and writes the JSON record.
ev() { "${FTCPG_BIN:-target/release/ftcpg}" eval --controller ft-cpg --model models/healthy --fault-model "$1" \
  --discriminator models/discriminator_HR --leg HR --seed 0 --json "${@:3}" > "$2"; }
