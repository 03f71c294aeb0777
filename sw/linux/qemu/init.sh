#!/bin/sh
# The QEMU guest's /init (busybox): load the modules, run fxtest, unload, check for leaks, power off.
# Lines "T <name> ok|FAIL ..." are checks, "I ..." information; sw/tests/test_linux_qemu.py reads them.
/bin/busybox mkdir -p /proc /sys /dev /tmp
/bin/busybox --install -s /bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mount -t debugfs none /sys/kernel/debug 2>/dev/null
BASE=$(cat /base)
NODE=/sys/bus/platform/devices/${BASE#0x}.raytracer
ok() { if [ "$2" = 0 ]; then echo "T $1 ok"; else echo "T $1 FAIL $3"; fi; }
# Leaks: the frame buffers come from CMA (CmaFree drops by both at probe). Freed pages first go to the per-cpu
# free lists, which CmaFree does not count, until the next CMA allocation drains them; so compare CmaFree after
# the test's unload with CmaFree after three more load/unload cycles: equal without a leak, 3 x 1352 kB lower
# with one.
cmafree() { awk '/CmaFree/ {print $2}' /proc/meminfo; }
near() { d=$(( $1 - $2 )); [ "${d#-}" -le 64 ]; }
echo "I kernel $(uname -r) $(grep -E 'CmaTotal|CmaFree' /proc/meminfo | tr -s ' ' | tr '\n' ' ')"

insmod /fxray_poke.ko base="$BASE" gicd="$(cat /gicd)" irq_id="$(cat /irq_id)"; ok poke_loaded $?
CMA0=$(cmafree)
# The window is RAM and reads 0: probe must refuse the ID.
insmod /fxray.ko
[ ! -e /dev/raytracer ] && dmesg | grep -q "ID 0x00000000: expected $(cat /id)"; ok probe_refuses_bad_id $?
rmmod fxray
# A version-1 map (the scene words read live, no FRAME_SEQ): refused too.
/fxtest setid old
insmod /fxray.ko
[ ! -e /dev/raytracer ] && dmesg | grep -q "ID 0x$(printf %08x $(( $(cat /id) - 1 ))): expected $(cat /id)"; ok probe_refuses_v1_id $?
rmmod fxray
/fxtest setid
insmod /fxray.ko irq_bound_ms=250; ok insmod $?
CMA_LOADED=$(cmafree)
[ -c /dev/raytracer ] && [ -e /sys/bus/platform/drivers/fxray/${BASE#0x}.raytracer ]; ok probe_bound $?
echo "I modalias $(cat $NODE/modalias)"
echo "I dev $(ls -l /dev/raytracer | tr -s ' ')"
grep -q 'raytracer' /proc/interrupts; ok irq_requested $? "$(grep raytracer /proc/interrupts)"
echo "I irq $(grep raytracer /proc/interrupts | tr -s ' ')"
echo "I probe $(dmesg | grep 'fxray id' | tail -1)"
/fxtest main; ok fxtest_exit $?
dmesg | grep -q 'polling STATUS from now on'; ok dmesg_polling_switch $?
rmmod fxray; ok unload $?
[ ! -e /dev/raytracer ]; ok unload_node_gone $?
CMA1=$(cmafree)
[ $(( CMA0 - CMA_LOADED )) -ge 1300 ]; ok probe_cma_used $? "CmaFree $CMA0 -> $CMA_LOADED kB"
R=0
for i in 1 2 3; do insmod /fxray.ko && [ -c /dev/raytracer ] && rmmod fxray || R=1; done
ok reload_cycles $R
CMA2=$(cmafree)
near "$CMA1" "$CMA2"; ok unload_no_leak $? "CmaFree $CMA1 -> $CMA2 kB over 3 load/unload cycles"
echo "I cma_free_kb before $CMA0 loaded $CMA_LOADED unloaded $CMA1 after_3_cycles $CMA2"
if [ -e /sys/kernel/debug/kmemleak ]; then
  echo scan > /sys/kernel/debug/kmemleak; sleep 1; echo scan > /sys/kernel/debug/kmemleak
  [ -z "$(cat /sys/kernel/debug/kmemleak)" ]; ok kmemleak $?
else
  echo "I kmemleak not in this kernel (CONFIG_DEBUG_KMEMLEAK off)"
fi
! dmesg | grep -qE 'Oops|BUG:|WARNING:|Unable to handle|Internal error'; ok no_oops $? "$(dmesg | grep -E 'Oops|BUG:|WARNING:' | head -3)"
dmesg | grep -E 'fxray|raytracer' | sed 's/^/I dmesg /'
echo "I done"
poweroff -f
