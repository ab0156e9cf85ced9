#!/usr/bin/env bash
# Render every sample's output workbook the way a user prints it: run each sample, convert the
# output to PDF with LibreOffice headless, and every page to PNG, so the pages can be looked at.
#
#   scripts/render.sh [OUT_DIR]            (default: target/render)
#   scripts/render.sh --docs               also refresh docs/manual-single-stage-charts.png
#
# Needs LibreOffice (soffice) and poppler-utils (pdftoppm, pdftotext); on Debian:
#   apt-get install --no-install-recommends libreoffice-calc poppler-utils
set -euo pipefail

cd "$(dirname "$0")/.."
docs=false
out=target/render
for arg in "$@"; do
  case "$arg" in
    --docs) docs=true ;;
    *) out=$arg ;;
  esac
done
for tool in soffice pdftoppm pdftotext; do
  command -v "$tool" >/dev/null || { echo "error: $tool not found (see the comment at the top)" >&2; exit 2; }
done

cargo build --release --quiet
mkdir -p "$out"
# A private LibreOffice profile: no lock shared with a running LibreOffice.
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT

for input in samples/*.xlsx; do
  stem=$(basename "$input" .xlsx)
  workbook="$out/$stem.skyaero.xlsx"
  target/release/skyaero run "$input" -o "$workbook" >/dev/null
  soffice -env:UserInstallation="file://$profile" --headless --convert-to pdf \
    --outdir "$out" "$workbook" >/dev/null 2>&1
  pdf="$out/$stem.skyaero.pdf"
  rm -f "$out/$stem"-page-*.png
  pdftoppm -png -r 60 "$pdf" "$out/$stem-page"
  pages=$(ls "$out/$stem"-page-*.png | wc -l)
  echo "$stem: $pdf, $pages pages ($out/$stem-page-*.png)"
done

if $docs; then
  pdf="$out/manual-single-stage.skyaero.pdf"
  pages=$(ls "$out"/manual-single-stage-page-*.png | wc -l)
  for ((p = 1; p <= pages; p++)); do
    if pdftotext -f "$p" -l "$p" "$pdf" - | grep -q "Charts of the important histories"; then
      mkdir -p docs
      pdftoppm -png -r 90 -f "$p" -l "$p" -singlefile "$pdf" docs/manual-single-stage-charts
      echo "docs/manual-single-stage-charts.png: page $p of $pdf"
      break
    fi
  done
fi
