#!/usr/bin/env bash
# Regenerates the held-out spoken commands and manifest.toml in this directory.
#
# Nothing here is used to tune the transcriber: its options, thresholds and word lists are chosen
# on ../ (the tuning set) only, and this set measures them on what they were not tuned on. Every
# voice variant, speaking rate, phrasing, scene and object name differs from the tuning set's, and
# so do the noise types and levels and the file formats:
# - voices: espeak-ng dialects and variants the tuning set does not use;
# - rates: 115–135 and 195–215 words per minute (the tuning set spans 140–190);
# - noise: pink at 15 dB, white and brown at 10 dB, and a fan/motor hum (a 100 Hz sawtooth with a
#   6 Hz wobble over brown noise) at 10 dB SNR, measured against the RMS of the speech alone;
# - formats: 16 kHz mono, 22.05 kHz stereo and 22.05 kHz mono, all 16-bit PCM.
# Silence: 0.3 s before and 0.5 s after the speech. Needs espeak-ng and sox (Debian packages
# `espeak-ng` and `sox`). `sox -R` keeps the noise repeatable.
set -euo pipefail
cd "$(dirname "$0")"

# id | scene | voice | words per minute | noise | SNR dB | rate Hz | channels | target | text
CLIPS='
01|electronics|en-gb-x-gbclan|130|none|0|16000|1|soldering iron|give the soldering iron more room
02|electronics|en-us+f4|200|hum|10|16000|1|cable reel|avoid the cable reel
03|electronics|en-gb-x-gbcwmd|120|none|0|22050|2||drift a little towards the back
04|electronics|en-gb+m5|210|pink|15|16000|1|multimeter|edge closer to the multimeter
05|electronics|en-us+klatt2|135|white|10|16000|1||veer right a bit
06|electronics|en-029+f5|125|none|0|22050|1|soldering iron|steer clear of the soldering iron
07|electronics|en-gb-x-gbclan|205|brown|10|16000|1|cable reel|head towards the cable reel
08|electronics|en-us-nyc+m1|130|none|0|16000|1||shift over to the left
09|lab|en-gb-x-gbcwmd|200|none|0|16000|1|microscope|keep your distance from the microscope
10|lab|en-us+f4|120|pink|15|22050|2|beaker|get nearer to the beaker
11|lab|en-gb+m5|130|hum|10|16000|1||nudge it forward
12|lab|en-us+klatt2|210|none|0|16000|1|test tube rack|back off from the test tube rack
13|lab|en-029+f5|135|brown|10|16000|1|microscope|hug the microscope
14|lab|en-gb-x-gbclan|125|none|0|16000|1||head a bit more to the front
15|lab|en-us-nyc+m1|205|white|10|16000|1|beaker|swing wide of the beaker
16|lab|en-gb-x-gbcwmd|130|none|0|16000|1|test tube rack|come closer to the test tube rack
17|pantry|en-us+f4|135|none|0|16000|1|cutting board|approach the cutting board
18|pantry|en-gb+m5|200|white|10|16000|1||drift to the right
19|pantry|en-us+klatt2|120|none|0|16000|1|knife block|stay clear of the knife block
20|pantry|en-029+f5|210|hum|10|22050|2|teapot|come a touch closer to the teapot
21|pantry|en-gb-x-gbclan|130|pink|15|16000|1||veer backwards slightly
22|pantry|en-us-nyc+m1|125|none|0|16000|1|cutting board|leave more space around the cutting board
23|pantry|en-gb-x-gbcwmd|205|brown|10|16000|1|knife block|keep well back from the knife block
24|pantry|en-us+f4|130|none|0|16000|1||shift a little to the left
25|packing|en-gb+m5|135|hum|10|16000|1|cardboard box|get right up close to the cardboard box
26|packing|en-us+klatt2|200|none|0|16000|1|tape dispenser|avoid the tape dispenser
27|packing|en-029+f5|120|white|10|16000|1||nudge it towards the back a bit
28|packing|en-gb-x-gbclan|210|none|0|22050|2|scissors|give the scissors a wide berth
29|packing|en-us-nyc+m1|130|pink|15|16000|1|tape dispenser|creep towards the tape dispenser
30|packing|en-gb-x-gbcwmd|125|hum|10|16000|1||drift a lot further forward
'

rms() { sox "$1" -n stat 2>&1 | awk '/RMS +amplitude/ {print $3}'; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# noise_of TYPE SECONDS OUT: a noise track at 16 kHz mono.
noise_of() {
  case "$1" in
    hum)
      sox -R -n -r 16000 -c 1 -b 16 "$work/buzz.wav" synth "$2" sawtooth 100 lowpass 900 tremolo 6 40
      sox -R -n -r 16000 -c 1 -b 16 "$work/air.wav" synth "$2" brownnoise
      sox -R -m -v 1 "$work/buzz.wav" -v 0.3 "$work/air.wav" "$3" gain -n -20
      ;;
    *) sox -R -n -r 16000 -c 1 -b 16 "$3" synth "$2" "${1}noise" gain -n -20 ;;
  esac
}

{
  echo '# Held-out spoken commands (never tuned on); written by make.sh, do not edit.'
  echo
  echo '[[scene]]'
  echo 'name = "electronics"'
  echo 'objects = ["soldering iron", "cable reel", "multimeter"]'
  echo
  echo '[[scene]]'
  echo 'name = "lab"'
  echo 'objects = ["microscope", "beaker", "test tube rack"]'
  echo
  echo '[[scene]]'
  echo 'name = "pantry"'
  echo 'objects = ["cutting board", "knife block", "teapot"]'
  echo
  echo '[[scene]]'
  echo 'name = "packing"'
  echo 'objects = ["cardboard box", "tape dispenser", "scissors"]'
} > manifest.toml

echo "$CLIPS" | while IFS='|' read -r id scene voice speed noise snr rate channels target text; do
  [ -z "$id" ] && continue
  file="held${id}.wav"
  espeak-ng -v "$voice" -s "$speed" -w "$work/raw.wav" "$text"
  sox "$work/raw.wav" -r 16000 -c 1 -b 16 "$work/speech.wav" gain -n -6
  sox "$work/speech.wav" "$work/padded.wav" pad 0.3 0.5
  if [ "$noise" = none ]; then
    cp "$work/padded.wav" "$work/mixed.wav"
  else
    noise_of "$noise" "$(soxi -D "$work/padded.wav")" "$work/noise.wav"
    gain=$(awk -v s="$(rms "$work/speech.wav")" -v n="$(rms "$work/noise.wav")" -v snr="$snr" \
      'BEGIN { printf "%.6f", s / n / (10 ^ (snr / 20)) }')
    sox -R -m -v 1 "$work/padded.wav" -v "$gain" "$work/noise.wav" -b 16 "$work/mixed.wav"
  fi
  sox "$work/mixed.wav" -r "$rate" -c "$channels" -b 16 "$file"
  {
    echo
    echo '[[clip]]'
    echo "file = \"$file\""
    echo "scene = \"$scene\""
    echo "text = \"$text\""
    [ -n "$target" ] && echo "target = \"$target\""
    echo "voice = \"$voice\""
    echo "words_per_minute = $speed"
    echo "noise = \"$noise\""
    [ "$noise" != none ] && echo "snr_db = $snr"
    echo "sample_rate = $rate"
    echo "channels = $channels"
  } >> manifest.toml
done
