"""Fuzzes the whole public Python surface (the bad-input policy of docs/conventions.md).

Hypothesis drives every public function, classmethod, method, property and operator of every
exported class with arbitrary arguments: NumPy arrays of random shape (0-length axes, rank up to
6, and the natural trailing shapes of each group so that calls get past the shape checks into
C++), of every dtype (floats of all widths, ints, unsigned, bools, complex, object), holding NaN,
±Inf, ±1e300, subnormals and -0.0; Python scalars, strings, None, nested lists; and valid or
NaN-filled group elements of other batch shapes and other groups. Each call must either return
output of a well-defined shape or raise ValueError/TypeError; anything else (another exception,
a crash) is a failure.

The driver runs in a subprocess (this file run as a script), so that a segfault or an abort in
the extension fails the test instead of killing pytest. Examples per callable:
KINEMA_FUZZ_EXAMPLES (default 40); hypothesis is derandomised (a fixed seed) and keeps no database.
"""

import os
import subprocess
import sys

import pytest

TARGETS = ["SO3", "SE3", "SO2", "SE2", "Slerp", "module"]


@pytest.mark.parametrize("target", TARGETS)
def test_every_public_callable_returns_or_raises_value_or_type_error(target):
    examples = os.environ.get("KINEMA_FUZZ_EXAMPLES", "40")
    proc = subprocess.run([sys.executable, __file__, target, examples], capture_output=True, text=True, timeout=1800)
    report = proc.stdout[-20000:] + proc.stderr[-20000:]
    assert proc.returncode == 0, f"fuzz driver for {target} exited with {proc.returncode}:\n{report}"
    print(proc.stdout.splitlines()[-1] if proc.stdout else "")


# ---- the driver (runs in the subprocess) ---------------------------------------------------------


def _driver(target: str, examples: int) -> int:
    import collections
    import inspect
    import itertools
    import resource
    import traceback
    import warnings

    import kinema
    import numpy as np
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import strategies as st
    from hypothesis.extra import numpy as hnp

    # Sizes drawn at random (identity(2**31), random(shape=...)) must fail with an error, not
    # take the machine's memory: cap the address space of this driver process at 8 GiB.
    resource.setrlimit(resource.RLIMIT_AS, (8 << 30, 8 << 30))
    warnings.simplefilter("ignore")
    np.seterr(all="ignore")
    groups = {"SO3": kinema.SO3, "SE3": kinema.SE3, "SO2": kinema.SO2, "SE2": kinema.SE2}

    specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        np.sqrt(0.5),
        np.pi,
        1e-12,
        1e-8,
        np.nan,
        np.inf,
        -np.inf,
        1e300,
        -1e300,
        5e-324,
        2.2250738585072014e-308,
        1e-310,
        1.0000001,
    ]
    float_elems = st.one_of(st.sampled_from(specials), st.floats(allow_nan=True, allow_infinity=True))
    dtypes = [
        np.float64,
        np.float32,
        np.float16,
        np.int64,
        np.int32,
        np.int8,
        np.uint8,
        np.uint64,
        np.bool_,
        np.complex128,
        np.complex64,
        np.longdouble,
        object,
    ]
    trailing = [(), (1,), (2,), (3,), (4,), (6,), (7,), (2, 2), (3, 3), (4, 4), (3, 4), (6, 6), (0,), (5,)]
    leading = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=3)
    shapes = st.one_of(
        st.builds(lambda a, b: tuple(a) + tuple(b), leading, st.sampled_from(trailing)),
        hnp.array_shapes(min_dims=0, max_dims=6, min_side=0, max_side=3),
    )

    def elements_for(dt):
        dt = np.dtype(dt)
        if dt.kind == "f":
            return float_elems.map(lambda x: dt.type(x))
        if dt.kind == "c":
            # Converted first, as the floats are: 1e300 becomes inf in complex64 (Hypothesis refuses
            # an element that the array's dtype cannot hold exactly).
            return st.builds(complex, float_elems, st.sampled_from([0.0, 1.0, np.nan, 1e300])).map(lambda z: dt.type(z))
        if dt.kind == "b":
            return st.booleans()
        info = np.iinfo(dt)
        return st.one_of(
            st.integers(-3, 10).filter(lambda v: info.min <= v <= info.max), st.sampled_from([info.min, info.max])
        )

    @st.composite
    def arrays(draw):
        dt = draw(st.sampled_from(dtypes))
        shape = draw(shapes)
        if dt is object:
            objs = st.one_of(
                float_elems, st.none(), st.text(max_size=3), st.integers(-5, 5), st.lists(st.floats(), max_size=2)
            )
            a = np.empty(shape, dtype=object)
            for idx in np.ndindex(*shape):
                a[idx] = draw(objs)
            return a
        if dt is np.longdouble:
            return draw(hnp.arrays(np.float64, shape, elements=float_elems)).astype(np.longdouble)
        a = draw(hnp.arrays(dt, shape, elements=elements_for(dt)))
        if draw(st.booleans()) and a.ndim >= 2:
            a = a.T  # not C-contiguous
        return a

    def element(cls, shape, kind):
        dim = cls.identity().parameters().shape[-1]
        if kind == "valid":
            return cls.random(shape=shape, rng=np.random.default_rng(7))
        if kind == "nan":
            return cls.from_parameters_unchecked(np.full(shape + (dim,), np.nan))
        if kind == "float32":
            return cls.random(shape=shape, rng=np.random.default_rng(8)).astype(np.float32)
        return cls.from_parameters_unchecked(np.full(shape + (dim,), 1e300))

    element_shapes = [(), (0,), (1,), (3,), (2, 3), (1, 1, 2)]
    elements = st.builds(
        element,
        st.sampled_from(list(groups.values())),
        st.sampled_from(element_shapes),
        st.sampled_from(["valid", "valid", "nan", "float32", "huge"]),
    )
    scalars = st.one_of(
        float_elems,
        st.integers(-5, 20),
        st.booleans(),
        st.none(),
        st.sampled_from(["xyz", "ZYX", "zxz", "XYZ", "xy", "abc", "", "xyzw", "left", "right", "xYz", "ZZX", "éλ"]),
        st.complex_numbers(max_magnitude=1e3),
    )
    nested = st.recursive(scalars, lambda c: st.lists(c, max_size=4), max_leaves=12)
    any_arg = st.one_of(arrays(), arrays(), arrays(), elements, scalars, nested)
    # Arguments that get past the shape and dtype checks into the C++ kernels: the natural
    # trailing shapes of the group under test, leading shapes that broadcast with the drawn self,
    # mostly ordinary numbers with some special values; and elements of the same group.
    natural = {
        "SO3": [(4,), (3,), (3, 3), (4,), (3,)],
        "SE3": [(7,), (3,), (6,), (4, 4), (3, 3), (7,), (3,)],
        "SO2": [(2,), (), (1,), (2, 2), (2,)],
        "SE2": [(3,), (2,), (4,), (3, 3), (3,), (2,)],
        "Slerp": [(), (1,), (3,)],
        "module": [(), (1,)],
    }[target]
    good_elems = st.one_of(st.floats(-10, 10), st.floats(-10, 10), st.floats(-10, 10), st.sampled_from(specials))

    @st.composite
    def good_arrays(draw):
        dt = draw(st.sampled_from([np.float64, np.float64, np.float32, np.int64, np.bool_]))
        shape = draw(st.sampled_from([(), (3,), (), (1,), (2, 3), (0,)])) + draw(st.sampled_from(natural))
        return draw(hnp.arrays(np.float64, shape, elements=good_elems, fill=st.nothing())).astype(dt)

    same_group = (
        st.builds(
            element,
            st.just(groups[target]),
            st.sampled_from([(), (), (1,), (3,), (2, 3), (0,)]),
            st.sampled_from(["valid", "valid", "nan", "float32", "huge"]),
        )
        if target in groups
        else st.nothing()
    )
    any_arg = st.one_of(good_arrays(), good_arrays(), good_arrays(), same_group, same_group, any_arg)
    kw_values = st.one_of(
        st.booleans(),
        st.booleans(),
        st.none(),
        st.sampled_from(["left", "right", "both", None, 1e300, np.nan, -1.0, 0, 2, "x"]),
        arrays(),
    )

    # Findings reported to the owner of the Python package and not yet fixed: label → text of the
    # traceback. Such a failure is printed as KNOWN and does not fail the test; a known finding
    # that no longer occurs is printed as such and its entry must go. Every finding so far is
    # fixed; identity/random(inf), the last, now raise ValueError (tests/python/test_batch.py).
    known: dict = {}
    counts = collections.Counter()
    failures = []
    known_seen = []
    allowed = (ValueError, TypeError)

    def check_output(r, depth=0):
        if depth > 4:
            return
        if isinstance(r, np.ndarray):
            assert all(isinstance(d, int) and d >= 0 for d in r.shape), r.shape
        elif isinstance(r, kinema.LieGroup):
            assert all(isinstance(d, int) and d >= 0 for d in r.shape), r.shape
            check_output(r.parameters(), depth + 1)
        elif isinstance(r, (tuple, list)):
            for x in r[:8]:
                check_output(x, depth + 1)
        elif inspect.isgenerator(r) or isinstance(r, collections.abc.Iterator):
            for x in itertools.islice(r, 8):
                check_output(x, depth + 1)
        elif type(r).__module__.startswith("scipy.spatial.transform"):
            check_output(r.as_matrix(), depth + 1)  # as_scipy(): SciPy's Rotation, RigidTransform
        elif (
            isinstance(r, (bool, int, float, complex, str, np.generic, type(None)))
            or r is NotImplemented
            or isinstance(r, (kinema.Slerp, np.dtype, type))
            or inspect.ismethod(r)
            or r is Ellipsis
        ):
            pass
        else:
            raise AssertionError(f"unexpected result type {type(r)}")

    def call(label, fn, args, kwargs):
        try:
            r = fn(*args, **kwargs)
        except allowed as e:
            counts[label, type(e).__name__] += 1
            return None
        except MemoryError:
            # Only for the callables that allocate a batch of a requested size.
            if label.endswith((".identity", ".random")):
                counts[label, "MemoryError"] += 1
                return None
            raise
        except NotImplementedError as e:
            # pow(r, n, modulus): SciPy's Rotation.__pow__ raises NotImplementedError too.
            if label.endswith("__pow__") and "modulus" in str(e):
                counts[label, "NotImplementedError"] += 1
                return None
            raise AssertionError(f"{label} raised NotImplementedError: {e}") from e
        except IndexError as e:
            # Python's sequence protocol: an out-of-range or invalid index is an IndexError (as
            # for NumPy arrays and SciPy's Rotation); only indexing may raise it.
            if label.endswith(("__getitem__", "__setitem__")):
                counts[label, "IndexError"] += 1
                return None
            raise AssertionError(f"{label} raised IndexError: {e}") from e
        except Exception as e:  # the finding: re-raised so that hypothesis shrinks it
            raise AssertionError(f"{label} raised {type(e).__name__}: {e}") from e
        check_output(r)
        counts[label, "returned"] += 1
        return r

    def params_of(fn):
        try:
            sig = inspect.signature(fn)
        except (TypeError, ValueError):
            return 1, 3, []
        pos = [p for p in sig.parameters.values() if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
        pos = [p for p in pos if p.name not in ("self", "cls")]
        required = sum(1 for p in pos if p.default is p.empty)
        varargs = any(p.kind == p.VAR_POSITIONAL for p in sig.parameters.values())
        kw = [p.name for p in sig.parameters.values() if p.default is not p.empty and p.kind != p.VAR_POSITIONAL]
        return required, len(pos) + (3 if varargs else 0), kw

    # (label, how to get the callable from a drawn self, number of args)
    def callables_of(cls):
        out = []
        dunders = [
            "__getitem__",
            "__setitem__",
            "__mul__",
            "__pow__",
            "__len__",
            "__iter__",
            "__bool__",
            "__repr__",
            "__copy__",
            "__deepcopy__",
            "__reduce__",
            "__init__",
        ]
        for name in sorted({n for n in dir(cls) if not n.startswith("_")} | {d for d in dunders if hasattr(cls, d)}):
            attr = inspect.getattr_static(cls, name)
            if isinstance(attr, property):
                out.append((f"{cls.__name__}.{name}", "property", name))
            elif isinstance(attr, (classmethod, staticmethod)):
                out.append((f"{cls.__name__}.{name}", "class", name))
            elif callable(attr):
                out.append((f"{cls.__name__}.{name}", "instance", name))
        return out

    def fuzz_callable(label, get_fn, self_strategy):
        @settings(
            max_examples=examples,
            derandomize=True,
            database=None,
            deadline=None,
            suppress_health_check=list(HealthCheck),
            phases=[Phase.generate, Phase.shrink],
        )
        @given(data=st.data())
        def run(data):
            self_obj = data.draw(self_strategy) if self_strategy is not None else None
            fn = get_fn(self_obj)
            if fn is None:
                return
            req, most, kws = params_of(fn)
            n = data.draw(st.integers(req, max(req, min(most, 4))))
            # Half of the arguments from the strategies that reach the C++ kernels (chosen by an
            # explicit draw: hypothesis's one_of alone rarely gets there).
            args = [data.draw(good_arrays() if data.draw(st.integers(0, 3)) < 2 else any_arg) for _ in range(n)]
            kwargs = {}
            for k in kws:
                if data.draw(st.integers(0, 7)) == 0:
                    kwargs[k] = data.draw(kw_values)
            call(label, fn, args, kwargs)

        print(f"fuzzing {label}", flush=True)
        try:
            run()
        except Exception:
            tb = traceback.format_exc(limit=6)
            if label in known and known[label] in tb:
                known_seen.append(label)
            else:
                failures.append((label, tb))

    if target in groups:
        cls = groups[target]
        selves = st.builds(
            element,
            st.just(cls),
            st.sampled_from(element_shapes),
            st.sampled_from(["valid", "valid", "valid", "nan", "float32", "huge"]),
        )
        for label, kind, name in callables_of(cls):
            if kind == "class":
                fuzz_callable(label, lambda _s, name=name: getattr(cls, name), None)
            elif kind == "property":

                def get_prop(s, name=name, label=label):
                    call(label, lambda: getattr(s, name), [], {})
                    return None

                fuzz_callable(label, get_prop, selves)
            elif name == "__init__":
                fuzz_callable(label, lambda _s: cls, None)
            else:
                fuzz_callable(label, lambda s, name=name: getattr(s.copy(), name), selves)
    elif target == "Slerp":

        def make_slerp(_s):
            return kinema.Slerp

        fuzz_callable("Slerp.__init__", make_slerp, None)
        slerps = st.builds(
            lambda n: kinema.Slerp(np.arange(n, dtype=float), kinema.SO3.random(n, rng=np.random.default_rng(3))),
            st.integers(2, 5),
        )
        fuzz_callable("Slerp.__call__", lambda s: s, slerps)
    else:
        saved = kinema.get_num_threads()
        for name in kinema.__all__:
            obj = getattr(kinema, name)
            if inspect.isfunction(obj):

                def fn_for(_s, obj=obj):
                    return obj

                fuzz_callable(f"kinema.{name}", fn_for, None)
                kinema.set_num_threads(saved)
        base = kinema.LieGroup
        for label, kind, name in callables_of(base):
            if kind == "class":
                fuzz_callable(label, lambda _s, name=name: getattr(base, name), None)

    total = sum(counts.values())
    per = collections.defaultdict(dict)
    for (label, outcome), c in counts.items():
        per[label][outcome] = c
    for label in sorted(per):
        print(f"  {label}: {per[label]}")
    for label in known_seen:
        print(f"KNOWN finding (reported, not yet fixed): {label}: {known[label]}")
    tried = {label for (label, _o) in counts}
    for label in sorted(set(known) - set(known_seen)):
        if label in tried or any(label == c for c in tried):
            print(f"known finding not triggered in this run (fixed, or not reached): {label}")
    for label, tb in failures:
        print(f"FAILURE in {label}:\n{tb}")
    print(f"{target}: {total} calls over {len(per)} callables, {len(failures)} failing callables", flush=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(_driver(sys.argv[1], int(sys.argv[2])))
