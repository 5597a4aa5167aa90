"""What a trial's last bits depend on besides the code and the packages: the kind of CPU it ran on."""
import platform


def cpu_kind():
    """str: the CPU's model and the widest SIMD level numpy dispatches to on it, say ``AMD EPYC, numpy
    X86_V3`` (AVX2) or ``..., numpy X86_V4`` (AVX-512).

    numpy and OpenBLAS choose their kernels by that level at run time, and kernels of two levels can
    round a last bit differently (a sum, a norm, a sine), so two records of one trial are byte-identical
    only when they were made on one kind; summary.json says which (``versions.cpu``).
    """
    model = platform.processor() or 'unknown CPU'
    try:
        with open('/proc/cpuinfo') as f:
            for line in f:
                if line.startswith('model name'):
                    model = line.split(':', 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        from numpy._core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__, __cpu_features__
    except ImportError:  # numpy < 2
        from numpy.core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__, __cpu_features__
    levels = [t for t in list(__cpu_baseline__) + list(__cpu_dispatch__) if __cpu_features__.get(t)]
    return '%s, numpy %s' % (model, levels[-1] if levels else 'baseline')
