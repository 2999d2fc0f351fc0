/* ARM MPS2 AN386 (Cortex-M4 with FPU), as QEMU's mps2-an386 machine models it:
 * ZBT SSRAM1 at 0x0 holds the code, SSRAM2/3 at 0x20000000 the data. A real board's
 * flash and RAM are smaller; the probe needs under 48 KiB of the first and under 64 KiB
 * of the second, the navigator's history included (scripts/embedded-build.sh checks both). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
