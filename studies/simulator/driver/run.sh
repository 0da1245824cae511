#!/bin/bash
# Rebuild and rerun the uscbp/mns BABBLE measurement from scratch.
# Step 0 (manual, cannot be scripted here): reconstruct the simulator files listed in MANIFEST.tsv
#   - every src/*.java of uscbp/mns @ e8e5c16c973d2201cbcfd9bb4560956aaf1a47fb  -> $MNS/src/
#     (except ImageProcess, LImage, LearnPDF, Master, Pentagon, CfgCell: not needed, see notes.md)
#   - KolParameters.res of uscbp/mns                                          -> $MNS/KolParameters.res
#   - objects/{erharm,ibar,sheet,box,pent,plate,coin,ring}.seg of jbonaiuto/mns2 @ 1fe60b88...  -> $MNS/objects/
#   (we used the read_file tool page by page, 16,000 chars per page, and checked total_chars)
set -e
MNS=${MNS:-/tmp/mns}
HERE=$(cd "$(dirname "$0")" && pwd)
TARGET=${TARGET:-12000}      # finished wrist-rotation trials to collect
MAXSEC=${MAXSEC:-2700}       # wall-clock limit for the babbling loop (s)
RUN=${RUN:-$MNS/runs/main}
cd "$MNS"
python3 "$HERE/verify_sources.py" "$MNS"
# local-only additions: two stubs (own code) + logging hooks into a COPY of Object3d.java
rm -rf stubs && cp -r "$HERE/stubs" stubs
rm -rf driver_src && mkdir -p driver_src && cp "$HERE/BabbleLog.java" "$HERE/BabbleDriver.java" driver_src/
python3 "$HERE/instrument.py" "$MNS"            # src/ -> src_instr/ (5 one-line hooks)
# 1) plain build of the unmodified simulator (sanity check, as in the brief)
rm -rf classes && mkdir classes
javac -encoding ISO-8859-1 -nowarn -sourcepath src:stubs -d classes src/*.java stubs/ImageProcess.java stubs/Acme/JPM/Encoders/*.java
# 2) instrumented build + driver
rm -rf classes_instr && mkdir classes_instr
javac -encoding ISO-8859-1 -nowarn -sourcepath src_instr:stubs:driver_src -d classes_instr \
      src_instr/*.java stubs/ImageProcess.java stubs/Acme/JPM/Encoders/*.java driver_src/*.java
# 3) display + gnuplot stand-in
command -v xvfb-run >/dev/null || apt-get install -y xvfb
mkdir -p bin && cp "$HERE/gnuplot" bin/gnuplot && chmod +x bin/gnuplot
export PATH="$MNS/bin:$PATH"
# 4) run (working dir must be $MNS: KolParameters.res and objects/ are opened relative to it)
rm -rf "$RUN" && mkdir -p "$RUN"
T0=$(date +%s)
timeout $((MAXSEC+300)) xvfb-run -a -s "-screen 0 1280x1024x24" taskset -c 0 \
   java -XX:+UseSerialGC -XX:ActiveProcessorCount=1 -Xmx768m -cp classes_instr \
   BabbleDriver "$RUN" "$TARGET" "$MAXSEC" > "$RUN/stdout.log" 2> "$RUN/stderr.log"
T1=$(date +%s)
echo "{\"target_rotation_trials\": $TARGET, \"max_seconds\": $MAXSEC, \"wall_seconds\": $((T1-T0)), \"java\": \"$(java -version 2>&1 | head -1 | tr -d '"')\", \"final_status\": \"$(grep DRIVER-FINAL "$RUN/stdout.log" | tail -1)\"}" > "$RUN/run_meta.json"
# 5) statistics
OUT=${OUT:-/tmp/simulator_out}; mkdir -p "$OUT"
python3 "$HERE/analyze.py" "$RUN" "$OUT"
