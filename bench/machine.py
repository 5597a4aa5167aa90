"""Shared by the benchmarks: one line that says what machine a figure came from."""
import os
import platform

from uav_explorer.core.machine import cpu_kind


def describe():
    """str: CPU model and numpy's SIMD level on it (which kernels ran, so which last bits a figure's
    trials have), core count, memory, Python and OS, for the first line of a benchmark."""
    mem = ''
    try:
        with open('/proc/meminfo') as f:
            kb = int(f.readline().split()[1])
            mem = ', %.0f GiB' % (kb / 2 ** 20)
    except (OSError, ValueError, IndexError):
        pass
    return 'machine: %s, %d cores%s, Python %s, %s' % (cpu_kind(), os.cpu_count() or 0, mem,
                                                       platform.python_version(), platform.platform(terse=True))


if __name__ == '__main__':
    print(describe())
