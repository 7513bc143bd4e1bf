#!/usr/bin/env bash
# Regenerates the spoken-command recordings and manifest.toml in this directory.
#
# Needs espeak-ng and sox (Debian packages `espeak-ng` and `sox`). Every clip is 16 kHz mono
# 16-bit PCM, with 0.4 s of silence before and 0.6 s after the speech (so silence trimming is
# exercised); clips marked `noise` get pink or white noise mixed in at 20 dB SNR, measured against
# the RMS of the speech alone. `sox -R` keeps the noise repeatable.
set -euo pipefail
cd "$(dirname "$0")"

# id | scene | espeak-ng voice | words per minute | noise (none, pink, white) | target | text
CLIPS='
01|bartender|en-us|160|none|crystal glasses|stay a bit further away from the glasses
02|bartender|en-gb|150|none|wine bottle|move closer to the bottle
03|bartender|en-us+f3|170|none||go to the left
04|bartender|en-gb-x-rp|140|pink|wine bottle|keep away from the wine bottle
05|bartender|en-029|160|none|cellphone|pass closer to the cellphone
06|bartender|en-us-nyc|180|none|crystal glasses|stay far away from the crystal glasses
07|bartender|en-gb-scotland|150|white|cellphone|move a little closer to the phone
08|bartender|en-us+m3|165|none|crystal glasses|fly higher over the glasses
09|bartender|en-gb+f2|155|none|wine bottle|slow down near the bottle
10|bartender|en-us|190|pink||go a bit to the right
11|bartender|en-gb|170|none|cellphone|stay further from the cellphone
12|bartender|en-us+f3|145|none|crystal glasses|move much closer to the crystal glasses
13|bartender|en-gb-x-rp|160|white|wine bottle|keep a safe distance from the wine bottle
14|bartender|en-029|150|none|cellphone|go lower near the phone
15|kitchen|en-us-nyc|160|none|coffee mug|move closer to the coffee mug
16|kitchen|en-gb-scotland|170|pink|kettle|stay away from the kettle
17|kitchen|en-us+m3|150|none|fruit bowl|go around the fruit bowl
18|kitchen|en-gb+f2|165|none|coffee mug|keep further away from the mug
19|kitchen|en-us|175|white||move a bit faster
20|kitchen|en-gb|140|none|fruit bowl|pass close to the bowl
21|kitchen|en-us+f3|160|none|kettle|stay a little further from the kettle
22|kitchen|en-gb-x-rp|185|pink|coffee mug|go to the right of the coffee mug
23|kitchen|en-029|155|none|fruit bowl|move slower near the fruit bowl
24|kitchen|en-us-nyc|150|none||go up a little
25|workshop|en-gb-scotland|160|white|laptop|stay away from the laptop
26|workshop|en-us+m3|170|none|toolbox|move closer to the toolbox
27|workshop|en-gb+f2|150|none|desk lamp|go higher over the desk lamp
28|workshop|en-us|165|pink|desk lamp|keep a bit further from the lamp
29|workshop|en-gb|180|none|laptop|pass closer to the laptop
30|workshop|en-us+f3|155|none|toolbox|stay much further away from the toolbox
31|workshop|en-gb-x-rp|160|white||go down a bit
32|workshop|en-029|170|none|desk lamp|move closer to the desk lamp
33|workshop|en-us-nyc|145|none|laptop|slow down when near the laptop
34|workshop|en-gb-scotland|175|pink|toolbox|go further to the left of the toolbox
35|bartender|en-us+m3|185|white|crystal glasses|stay a bit further away from the glasses
36|bartender|en-gb+f2|175|pink|wine bottle|move closer to the bottle
'

rms() { sox "$1" -n stat 2>&1 | awk '/RMS +amplitude/ {print $3}'; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

{
  echo '# Spoken commands for the speech tests and benchmark; written by make.sh, do not edit.'
  echo
  echo '[[scene]]'
  echo 'name = "bartender"'
  echo 'objects = ["wine bottle", "crystal glasses", "cellphone"]'
  echo
  echo '[[scene]]'
  echo 'name = "kitchen"'
  echo 'objects = ["coffee mug", "fruit bowl", "kettle"]'
  echo
  echo '[[scene]]'
  echo 'name = "workshop"'
  echo 'objects = ["toolbox", "laptop", "desk lamp"]'
} > manifest.toml

echo "$CLIPS" | while IFS='|' read -r id scene voice speed noise target text; do
  [ -z "$id" ] && continue
  file="cmd${id}.wav"
  espeak-ng -v "$voice" -s "$speed" -w "$work/raw.wav" "$text"
  sox "$work/raw.wav" -r 16000 -c 1 -b 16 "$work/speech.wav" gain -n -6
  sox "$work/speech.wav" "$work/padded.wav" pad 0.4 0.6
  if [ "$noise" = none ]; then
    cp "$work/padded.wav" "$file"
  else
    duration=$(soxi -D "$work/padded.wav")
    sox -R -n -r 16000 -c 1 -b 16 "$work/noise.wav" synth "$duration" "${noise}noise" gain -n -20
    gain=$(awk -v s="$(rms "$work/speech.wav")" -v n="$(rms "$work/noise.wav")" \
      'BEGIN { printf "%.6f", s / n / 10 }')
    sox -R -m -v 1 "$work/padded.wav" -v "$gain" "$work/noise.wav" -b 16 "$file"
  fi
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
  } >> manifest.toml
done
