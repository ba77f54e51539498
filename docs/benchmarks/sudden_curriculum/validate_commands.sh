cd "$(dirname "$0")/../../.."
B=target/release/ftcpg
O=docs/benchmarks/sudden_curriculum
m=/tmp/fault_FL_sudden_cur3884
ev() { "$B" eval --controller ft-cpg --model models/healthy --fault-model "$m" --discriminator models/discriminator_FL --leg FL --seed 0 --json "${@:2}" > "$1" 2>/tmp/logs/eval_err.log; }
ev $O/FL_val40_sudden_fault_FL_sudden_cur3884.json --states all --robots 40 --sudden
ev $O/FL_val40_start_fault_FL_sudden_cur3884.json --states all --robots 40
echo done
