#!/usr/bin/env bash
# Regenerates tests/data/workbooks/libreoffice/: files LibreOffice itself wrote from our template
# (legacy files read as they are). The tests never call LibreOffice.
#   scripts/libreoffice-fixtures.sh
# * skyaero-template.{xls,xlsx,xlsm,ods}: templates/skyaero-template.xlsx saved by LibreOffice in
#   each format. Our TRUE()/FALSE() formula booleans come back as 1/0 numbers with cached
#   formula results in .xls/.xlsx/.xlsm, as in old SKYAERO workbooks.
# * hand-edits.{xls,xlsx,xlsm,ods}: the same after the edits users make by hand, saved by
#   LibreOffice: phase-table booleans typed as text (false, "TRUE ", TRUE) and as plain 0/1
#   numbers, numbers typed as text (C21 "100", C35 " 12 "), an input given as a formula whose
#   cached result is the value (C30 =1000+898).
# A profile that recalculates every formula on load makes the white cells LibreOffice's own
# results.
set -euo pipefail
cd "$(dirname "$0")/.."
out=tests/data/workbooks/libreoffice
profile=$(mktemp -d)
work=$(mktemp -d)
trap 'rm -rf "$profile" "$work"' EXIT
mkdir -p "$profile/user" "$out"
cat > "$profile/user/registrymodifications.xcu" <<'XCU'
<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry" xmlns:xs="http://www.w3.org/2001/XMLSchema" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="OOXMLRecalcMode" oor:op="fuse"><value>0</value></prop></item>
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="ODFRecalcMode" oor:op="fuse"><value>0</value></prop></item>
</oor:items>
XCU
lo() { # lo FORMAT[:FILTER] OUTDIR FILE
  soffice -env:UserInstallation="file://$profile" --headless --convert-to "$1" --outdir "$2" "$3" >/dev/null
}
# LibreOffice's own .xlsx of the template, then the hand edits applied to its sheet XML.
lo xlsx "$work/lo" templates/skyaero-template.xlsx
python3 - "$work/lo/skyaero-template.xlsx" "$work/hand-edits.xlsx" <<'PY'
import re, sys, zipfile
src, dst = sys.argv[1], sys.argv[2]
def text(ref, s): return f'<c r="{ref}" t="inlineStr"><is><t xml:space="preserve">{s}</t></is></c>'
edits = {
    "C47": '<c r="C47" t="n"><v>0</v></c>', "C48": text("C48", "false"),
    "C49": text("C49", "TRUE "), "C50": '<c r="C50" t="n"><v>1</v></c>', "C51": text("C51", "TRUE"),
    "C21": text("C21", "100"), "C35": text("C35", " 12 "),
    "C30": '<c r="C30" t="n"><f>1000+898</f><v>1898</v></c>',
}
zin = zipfile.ZipFile(src)
with zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
    for item in zin.infolist():
        data = zin.read(item.filename)
        if item.filename == "xl/worksheets/sheet1.xml":
            s = data.decode()
            for ref, cell in edits.items():
                s, n = re.subn(r'<c r="%s"[^>]*?(?:/>|>.*?</c>)' % ref, cell, s, count=1)
                assert n == 1, ref
            data = s.encode()
        zout.writestr(item, data)
PY
for name in templates/skyaero-template.xlsx "$work/hand-edits.xlsx"; do
  for fmt in xls xlsx ods 'xlsm:Calc MS Excel 2007 VBA XML'; do
    lo "$fmt" "$out" "$name"
  done
done
# * typed-number.{xls,xlsx,ods}: the template after a user types 60 over the FALSE of DT_MC (C70,
#   a number-or-FALSE cell), saved by LibreOffice: the number must stay a number in every format
#   (with a TRUE/FALSE number format LibreOffice saved it as an .ods boolean, shown as TRUE).
python3 - templates/skyaero-template.xlsx "$work/typed-number.xlsx" <<'PY'
import re, sys, zipfile
src, dst = sys.argv[1], sys.argv[2]
zin = zipfile.ZipFile(src)
with zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
    for item in zin.infolist():
        data = zin.read(item.filename)
        if item.filename == "xl/worksheets/sheet1.xml":
            s = data.decode()
            m = re.search(r'<c r="C70" (s="\d+") t="b"><v>0</v></c>', s)
            assert m, "C70 is no longer DT_MC's FALSE"
            s = s.replace(m.group(0), '<c r="C70" %s><v>60</v></c>' % m.group(1))
            data = s.encode()
        zout.writestr(item, data)
PY
for fmt in xls xlsx ods; do
  lo "$fmt" "$out" "$work/typed-number.xlsx"
done
# * trigger-delays.{xls,xlsx,ods}: the template after a user puts the drogue on apogee with a
#   2.5 s delay and the main at 1,500 ft AGL with a 1 s delay (C93-C98), the coast and drogue
#   phases left to the triggers (D51, D58: 9999 s), saved by LibreOffice.
python3 - templates/skyaero-template.xlsx "$work/trigger-delays.xlsx" <<'PY'
import re, sys, zipfile
src, dst = sys.argv[1], sys.argv[2]
def text(ref, s): return f'<c r="{ref}" t="inlineStr"><is><t xml:space="preserve">{s}</t></is></c>'
def number(ref, v): return f'<c r="{ref}" t="n"><v>{v}</v></c>'
edits = {
    "C93": text("C93", "apogee"), "C95": number("C95", 2.5),
    "C96": text("C96", "descent_altitude"), "C97": number("C97", 1500), "C98": number("C98", 1),
    "D51": number("D51", 9999), "D58": number("D58", 9999),
}
zin = zipfile.ZipFile(src)
with zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
    for item in zin.infolist():
        data = zin.read(item.filename)
        if item.filename == "xl/worksheets/sheet1.xml":
            s = data.decode()
            for ref, cell in edits.items():
                s, n = re.subn(r'<c r="%s"[^>]*?(?:/>|>.*?</c>)' % ref, cell, s, count=1)
                assert n == 1, ref
            data = s.encode()
        zout.writestr(item, data)
PY
for fmt in xls xlsx ods; do
  lo "$fmt" "$out" "$work/trigger-delays.xlsx"
done
# * typed-number-boolean-format.ods: the same under the TRUE/FALSE number format older
#   templates had: LibreOffice saves C70 as `boolean-value="60"`, which the reader reads as 60.
python3 - "$work/typed-number.xlsx" "$work/typed-number-boolean-format.xlsx" <<'PY'
import sys, zipfile
src, dst = sys.argv[1], sys.argv[2]
zin = zipfile.ZipFile(src)
with zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
    for item in zin.infolist():
        data = zin.read(item.filename)
        if item.filename == "xl/styles.xml":
            new = 'formatCode="General;-General;&quot;FALSE&quot;"'
            assert new.encode() in data
            data = data.replace(new.encode(), b'formatCode="&quot;TRUE&quot;;&quot;TRUE&quot;;&quot;FALSE&quot;"')
        zout.writestr(item, data)
PY
lo ods "$out" "$work/typed-number-boolean-format.xlsx"
ls -l "$out"
