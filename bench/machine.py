"""Shared by the benchmarks: one line that says what machine a figure came from."""
import os
import platform


def describe():
    """str: CPU model, core count, memory, Python and OS, for the first line of a benchmark."""
    cpu = platform.processor() or 'unknown CPU'
    try:
        with open('/proc/cpuinfo') as f:
            for line in f:
                if line.startswith('model name'):
                    cpu = line.split(':', 1)[1].strip()
                    break
    except OSError:
        pass
    mem = ''
    try:
        with open('/proc/meminfo') as f:
            kb = int(f.readline().split()[1])
            mem = ', %.0f GiB' % (kb / 2 ** 20)
    except (OSError, ValueError, IndexError):
        pass
    return 'machine: %s, %d cores%s, Python %s, %s' % (cpu, os.cpu_count() or 0, mem, platform.python_version(),
                                                       platform.platform(terse=True))


if __name__ == '__main__':
    print(describe())
