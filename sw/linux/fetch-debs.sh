#!/usr/bin/env bash
# Fetch and unpack the Debian armhf packages the module build and the QEMU test need, without changing the
# host's dpkg architecture list: a private apt state (lists + cache) that also knows armhf, `apt-get download`,
# then `dpkg-deb -x` into one sysroot.
#   sw/linux/fetch-debs.sh DIR      -> DIR/root/usr/src/linux-headers-<abi>-armmp, DIR/root/boot/vmlinuz-<abi>-armmp,
#                                      DIR/root/usr/lib/linux-kbuild-6.1 (amd64), DIR/root/bin/busybox (armhf)
# Idempotent: DIR/stamp holds the kernel ABI once everything is unpacked. Needs the network to Debian's archive
# only on the first run. Called by `sw/dev setup-linux`.
set -euo pipefail
DIR=${1:?usage: fetch-debs.sh DIR}
mkdir -p "$DIR"
DIR=$(cd "$DIR" && pwd)
[ -s "$DIR/stamp" ] && [ -d "$DIR/root/usr/src/linux-headers-$(cat "$DIR/stamp")-armmp" ] && exit 0
APT=(apt-get -q -o Dir::State::Lists="$DIR/apt/lists" -o Dir::Cache="$DIR/apt/cache"
     -o APT::Architectures::=amd64 -o APT::Architectures::=armhf -o Debug::NoLocking=1 -o APT::Sandbox::User=root)
mkdir -p "$DIR/apt/lists/partial" "$DIR/apt/cache/archives/partial" "$DIR/debs"
"${APT[@]}" update >/dev/null
CACHE=(apt-cache -o Dir::State::Lists="$DIR/apt/lists" -o Dir::Cache="$DIR/apt/cache"
       -o APT::Architectures::=amd64 -o APT::Architectures::=armhf)
# The ABI the archive's linux-image-armmp meta package points at, e.g. 6.1.0-59.
img=$("${CACHE[@]}" depends linux-image-armmp:armhf | sed -n 's/.*Depends: \(linux-image-[0-9.]*-[0-9]*-armmp\)\(:armhf\)\{0,1\}$/\1/p' | head -1)
[ -n "$img" ] || { echo "fetch-debs: no linux-image-armmp:armhf in the archive" >&2; exit 1; }
abi=${img#linux-image-}; abi=${abi%-armmp}
kb=$("${CACHE[@]}" depends "linux-headers-$abi-common" | sed -n 's/.*Depends: \(linux-kbuild-[0-9.]*\).*/\1/p' | head -1)
[ -n "$kb" ] || kb=linux-kbuild-6.1
cd "$DIR/debs"
"${APT[@]}" download "linux-headers-$abi-armmp:armhf" "linux-headers-$abi-common" "$kb:amd64" \
  "linux-image-$abi-armmp:armhf" "busybox-static:armhf" >/dev/null
rm -rf "$DIR/root"
for d in ./*.deb; do dpkg-deb -x "$d" "$DIR/root"; done
# The armmp Makefile includes the common one by its installed path: point it into the sysroot.
sed -i "s|^include /usr/src/|include $DIR/root/usr/src/|" "$DIR/root/usr/src/linux-headers-$abi-armmp/Makefile"
echo "$abi" > "$DIR/stamp"
echo "fetch-debs: kernel $abi-armmp unpacked in $DIR/root" >&2
