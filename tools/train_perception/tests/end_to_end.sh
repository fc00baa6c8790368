#!/usr/bin/env bash
# The perception tools end to end on a tiny dataset, in CI time: render a BOP dataset, label it, train both networks
# for a few iterations (stopping and resuming once), fine-tune one on a mix with a second dataset, export them to
# ONNX and run them in their plugins through the accuracy graph. It checks that the pieces fit, not that the models are any good.
#   tests/end_to_end.sh BUILD_DIR
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
bin="$1/bin"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$root"
py=/usr/bin/python3

"$bin/pushflow" run graphs/make_dataset.pbtxt --quiet --set bop.num_images=40 --set "bop.output_dir=$work/data" \
  --set "driver.step_log=$work/data/step_log.csv"
"$bin/pushflow-code-labels" --dataset "$work/data"
test -f "$work/data/train/000000/code/000000_000000.png"

tiny=(--dataset "$work/data" --out-dir "$work/model" --widths 4,4,8,8 --batch 2 --val-views 4 --val-every 2
      --threads 1)
# Stop after 2 of 4 iterations (exit 3, a checkpoint), then resume to the end and export.
set +e
$py tools/train_perception/train_zebrapose.py "${tiny[@]}" --name zp --iterations 4 --minutes 0.0001
code=$?
set -e
test "$code" -eq 3
$py tools/train_perception/train_zebrapose.py "${tiny[@]}" --name zp --iterations 4 --resume 2>&1 | tee "$work/log"
grep -q "resumed" "$work/log"
test -f "$work/model/zp.onnx" -a -f "$work/model/zp.model.pbtxt" -a -f "$work/model/zp.sha256"
(cd "$work/model" && sha256sum -c zp.sha256)

"$bin/pushflow" run graphs/eval_bop_zebrapose.pbtxt --quiet --set "player.dataset_dir=$work/data" \
  --set "codes.model=$work/model/zp.model.pbtxt" --set "accuracy.results_csv=$work/results.csv" 2>&1 |
  tee "$work/eval.log"
# The plugin loaded the network just trained (its card's name) and answered the RoIs.
grep -q "model 'zp'" "$work/eval.log"
grep -Eq "\[codes\] ([0-9]+) RoIs" "$work/eval.log"

# Fine-tuning: the network just trained, on a mix of that dataset and a second one of another seed (other scenes,
# another look), weighted 3 to 1.
"$bin/pushflow" run graphs/make_dataset.pbtxt --quiet --set bop.num_images=40 --set "bop.output_dir=$work/data2" \
  --set "driver.step_log=$work/data2/step_log.csv" --set executor.seed=2
"$bin/pushflow-code-labels" --dataset "$work/data2"
$py tools/train_perception/train_zebrapose.py --dataset "$work/data:3" --dataset "$work/data2" \
  --init "$work/model/zp.model.pbtxt" --out-dir "$work/model" --widths 4,4,8,8 --batch 2 --val-views 4 --val-every 2 \
  --threads 1 --name zp_tuned --iterations 2 2>&1 | tee "$work/tune.log"
grep -q "started from '$work/model/zp.onnx' (18 convolutions)" "$work/tune.log"
(cd "$work/model" && sha256sum -c zp_tuned.sha256)

$py tools/train_perception/train_detector.py "${tiny[@]}" --name det --iterations 2
(cd "$work/model" && sha256sum -c det.sha256)
"$bin/pushflow" run graphs/eval_bop_cnn_detector.pbtxt --quiet --set "player.dataset_dir=$work/data" \
  --set "roi.model=$work/model/det.model.pbtxt" --set "roi.min_score=0" --set "codes.model=$work/model/zp.model.pbtxt" \
  --set "accuracy.results_csv=$work/results_detector.csv" 2>&1 | tee "$work/eval_detector.log"
grep -q "detector 'det'" "$work/eval_detector.log"
echo "end to end: dataset -> labels -> training (stopped and resumed), fine-tuning on a mix -> ONNX -> zebrapose and cnn_detector: ok"
