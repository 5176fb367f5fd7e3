"""The module's surface: every public name documented and in the .pyi stub, and the GIL released
during long calls (another Python thread runs meanwhile)."""

import inspect
import pathlib
import re
import threading
import time

import multimorph as mm


def public_members(cls):
    for name, member in vars(cls).items():
        if not name.startswith("_"):
            yield name, member


def test_every_public_name_is_documented_and_in_the_stub():
    stub = (pathlib.Path(mm.__file__).parent / "__init__.pyi").read_text()
    for name in mm.__all__:
        if name == "__version__":
            continue
        obj = getattr(mm, name)
        assert (obj.__doc__ or "").strip(), name
        kind = "class" if inspect.isclass(obj) else "def"
        assert re.search(rf"^{kind} {name}\b", stub, re.M), f"{name} missing from the stub"
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member_name, member in public_members(obj):
                doc = (member.__doc__ or "").strip()
                # pybind11 puts the signature first: a documented member has more than that line.
                assert doc and not re.fullmatch(rf"{member_name}\(.*\).*", doc), f"{name}.{member_name}"
                assert re.search(rf"\b{member_name}\b", stub), f"{name}.{member_name} missing from the stub"
    # Nothing in the extension is left out of the package's names (helpers start with _).
    from multimorph import _multimorph

    exported = {n for n in dir(_multimorph) if not n.startswith("_")}
    assert exported <= set(mm.__all__), exported - set(mm.__all__)


def longest_pause_of_this_thread(call):
    """Runs call() in another thread; returns (its seconds, the longest this thread could not run meanwhile)."""
    worker = threading.Thread(target=call)
    start = last = time.perf_counter()
    longest = 0.0
    worker.start()
    while worker.is_alive():  # with the GIL held by the call, this loop stops until it returns
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    worker.join()
    return time.perf_counter() - start, longest


def test_long_calls_release_the_gil():
    V, F = mm.make_shape("bowling_pin", 40)
    fine = mm.make_shape("bowling_pin", 90)
    calls = {
        "sphere_map": lambda: mm.sphere_map(*fine),
        "make_compatible": lambda: mm.make_compatible([(V, F), mm.make_shape("cube", 20)], grid="ico:4"),
        "render": lambda: mm.render(V, F, width=1200, height=900, supersample=3),
    }
    for name, call in calls.items():
        # Held, the GIL stops this thread for the whole call, every time. Released, only the
        # scheduler stops it, which on a loaded machine (ctest -j2 beside a browser) can take a
        # third of a short call: the best of three tries is the one that shows the GIL.
        tries = [longest_pause_of_this_thread(call) for _ in range(3)]
        seconds, pause = min(tries, key=lambda t: t[1] / t[0])
        assert seconds > 0.05 and pause < 0.5 * seconds, f"{name}: {seconds:.3f} s, this thread paused {pause:.3f} s"
    # The yardstick: analyze() keeps the GIL (it is quick), so this thread waits for all of it.
    big = mm.make_shape("sphere", 300)
    seconds, pause = longest_pause_of_this_thread(lambda: mm.analyze(*big))
    assert pause > 0.5 * seconds
