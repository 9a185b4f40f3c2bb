#!/usr/bin/env bash
# Builds the Debian package from a built release tree, installs it on this machine and checks the
# installed result: `imuwb --version`, a headless `imuwb report` of a simulated session (vector
# PDF with the expected sections), the desktop file, the AppStream metainfo, the MIME type, and
# the GUI starting under Xvfb (still alive after a few seconds, then terminated).
#
#   packaging/ci-package-check.sh [BUILD_DIR]      (default build/release; run as root or with sudo)
#
# Called by .ci/run after the release build. Exit status 0 only when every check passed.
set -euo pipefail

src_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=$(cd "${1:-$src_dir/build/release}" && pwd)
work=$(mktemp -d /tmp/imuwb-package-check.XXXXXX)
trap 'rm -rf "$work"' EXIT
app_id=io.github.imuwb.ImuWorkbench
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

step() { printf '\n== %s\n' "$*"; }
fail() { printf 'ci-package-check: FAILED: %s\n' "$*" >&2; exit 1; }

step "cpack -G DEB in $build_dir"
(cd "$build_dir" && cpack -G DEB -B "$work/pkg") || fail "cpack"
deb=$(find "$work/pkg" -maxdepth 1 -name 'imu-workbench_*.deb' | head -n 1)
[ -n "$deb" ] || fail "no .deb written in $work/pkg"
dpkg-deb --info "$deb"
depends=$(dpkg-deb --field "$deb" Depends)
echo "Depends: $depends"
case "$depends" in *libqt6gui6*) ;; *) fail "Depends lacks libqt6gui6 (dpkg-shlibdeps not run?)" ;; esac
contents=$(dpkg-deb --contents "$deb")
# Every file under /usr (a relative DESTINATION with an unset CMAKE_INSTALL_DATADIR once put the
# sample session in /imu-workbench/samples).
outside=$(awk '{print $6}' <<<"$contents" | grep -v -E '^\./$|^\./usr/' || true)
[ -z "$outside" ] || fail "files outside /usr in the package: $outside"
for f in ./usr/bin/imuwb ./usr/bin/imu-workbench ./usr/share/applications/$app_id.desktop \
         ./usr/share/metainfo/$app_id.metainfo.xml ./usr/share/mime/packages/$app_id.xml \
         ./usr/share/icons/hicolor/scalable/apps/$app_id.svg \
         ./usr/share/icons/hicolor/48x48/apps/$app_id.png ./usr/share/man/man1/imuwb.1 \
         ./usr/share/imu-workbench/datasheets/vn100.json ./usr/share/imu-workbench/samples/; do
  grep -qF " $f" <<<"$contents" || fail "the package lacks $f"
done

step "apt-get install $deb"
cp "$deb" "$work/"
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y "$work/$(basename "$deb")" \
  || fail "apt-get install"

# The installed package must stand alone: the build and source trees go out of the way (renamed,
# put back on exit), so that a path compiled in from the build machine cannot be what works.
away=()
put_back() {  # the last moved first: the build tree may lie inside the source tree
  local i pair
  for ((i = ${#away[@]} - 1; i >= 0; i--)); do
    pair=${away[i]}
    mv "${pair#*|}" "${pair%%|*}" || echo "ci-package-check: could not put back ${pair%%|*}" >&2
  done
  rm -rf "$work"
}
trap put_back EXIT
hide() {
  local d=$1
  [ -e "$d" ] || return 0
  mv "$d" "$d.moved-by-package-check"
  away+=("$d|$d.moved-by-package-check")
}
step "build and source trees moved out of the way"
hide "$build_dir"
hide "$src_dir"
cd /

step "installed imuwb --version"
version=$(/usr/bin/imuwb --version) || fail "imuwb --version"
echo "$version"
case "$version" in "imuwb "*) ;; *) fail "unexpected version text: $version" ;; esac

step "installed imuwb simulate --out, analyze --datasheet vn100"
/usr/bin/imuwb simulate --duration 600 --out "$work/sim.imuwb" || fail "imuwb simulate"
/usr/bin/imuwb analyze "$work/sim.imuwb" --datasheet vn100 --json >"$work/analyze.json" \
  || fail "imuwb analyze --datasheet vn100"
grep -q '"VN-100"' "$work/analyze.json" || fail "imuwb analyze did not compare with the VN-100 datasheet"
# The programs' constant data (.rodata; debug line tables may name the build tree, harmlessly).
for exe in /usr/bin/imuwb /usr/bin/imu-workbench; do
  objcopy --dump-section .rodata="$work/rodata" "$exe" "$work/exe.copy" || fail "objcopy $exe"
  if strings "$work/rodata" | grep -F -e "$src_dir" -e "$build_dir"; then
    fail "$exe has the build machine's source or build tree compiled in"
  fi
done

step "headless imuwb report on a simulated session"
env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM -u XDG_RUNTIME_DIR \
  /usr/bin/imuwb report "$work/sim.imuwb" --datasheet vn100 --out "$work/sim.pdf" 2>"$work/report.err" \
  || { cat "$work/report.err"; fail "imuwb report (PDF)"; }
cat "$work/report.err"
if grep -q 'XDG_RUNTIME_DIR' "$work/report.err"; then fail "headless imuwb report warns about XDG_RUNTIME_DIR"; fi
env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM \
  /usr/bin/imuwb report "$work/sim.imuwb" --datasheet vn100 --out "$work/sim.html" \
  || fail "imuwb report (HTML)"
text=$(pdftotext -layout "$work/sim.pdf" -) || fail "pdftotext"
for section in "1. Session" "Data quality" "2. Statistics" "Tilt and field magnitude" \
               "3. Time series and histograms" "4. Allan deviation" "5. Noise parameters" \
               "6. Datasheet comparison" "7. Reading of the results"; do
  grep -qF "$section" <<<"$text" || fail "the report lacks the section '$section'"
done
images=$(pdfimages -list "$work/sim.pdf" | tail -n +3 | wc -l)
[ "$images" -eq 0 ] || fail "the PDF holds $images raster images (plots must be vector)"
if grep -Eq '(src|href)=|<link|url\(' "$work/sim.html"; then fail "the HTML references other files"; fi
echo "report: $(stat -c %s "$work/sim.pdf") bytes PDF, sections present, no raster images"

step "desktop file, metainfo and MIME type"
desktop-file-validate "/usr/share/applications/$app_id.desktop" || fail "desktop-file-validate"
appstreamcli validate --no-net "/usr/share/metainfo/$app_id.metainfo.xml" || fail "appstreamcli"
grep -q 'application/x-imuwb-session' /usr/share/mime/globs2 \
  || fail "the MIME database does not know application/x-imuwb-session (update-mime-database?)"
grep -q "application/x-imuwb-session" /usr/share/applications/mimeinfo.cache 2>/dev/null \
  || echo "note: mimeinfo.cache not refreshed (desktop-file-utils trigger absent)"
man -l /usr/share/man/man1/imuwb.1 >/dev/null 2>&1 || echo "note: man not installed, page not rendered"

step "the installed GUI under Xvfb, on its embedded default (simulated VN-100, bundled sample)"
# With no file given it opens the bundled sample session from /usr/share/imu-workbench/samples
# and says so on stderr ("imu-workbench: opened PATH").
HOME="$work/home" xvfb-run -a -s "-screen 0 1280x800x24" sh -c '
  env QT_QPA_PLATFORM=xcb /usr/bin/imu-workbench 2>"$1/gui.err" & pid=$!
  sleep 8
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid"; wait "$pid" 2>/dev/null || true; echo "imu-workbench was alive after 8 s"; exit 0
  fi
  wait "$pid"; echo "imu-workbench exited early with status $?"; exit 1' sh "$work" \
  || { cat "$work/gui.err"; fail "the GUI did not stay up under Xvfb"; }
cat "$work/gui.err"
grep -qF "opened /usr/share/imu-workbench/samples/vn100-stationary-1h-40hz.imuwb" "$work/gui.err" \
  || fail "the installed GUI did not open its bundled sample session"

step "all package checks passed"
