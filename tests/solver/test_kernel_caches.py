"""The numba caches of the component packages' kernels follow the generic kernels they
call.

numba keys a cached kernel on the source of its own file only: a kernel of
``solver/rings/kernels.py`` that calls ``lcp_tridiag`` keeps its compiled copy of the old
``lcp_tridiag`` after ``solver/lubrication/kernels.py`` changes. Each such module holds
``GENERIC_SOURCE``, the hash of the generic source it calls (found from the kernels'
globals, transitively); this test fails when the two part, and updating the hash changes
the caller's file, which rebuilds its cache.
"""

import hashlib
import importlib
import inspect

import pytest
from numba.core.registry import CPUDispatcher

GENERIC = "solver.lubrication.kernels"


def generic_source_hash(module_name: str) -> tuple[str, list[str]]:
    """sha256 of the source of every generic kernel the kernels of ``module_name`` reach,
    with the generic module's numeric constants those read; and their names."""
    generic = vars(importlib.import_module(GENERIC))
    mod = importlib.import_module(module_name)
    todo = [
        f
        for f in vars(mod).values()
        if isinstance(f, CPUDispatcher) and f.py_func.__module__ == module_name
    ]
    found: dict[str, str] = {}
    done: set[int] = set()
    while todo:
        f = todo.pop()
        if id(f) in done:
            continue
        done.add(id(f))
        scope = f.py_func.__globals__
        for name in f.py_func.__code__.co_names:
            obj = scope.get(name)
            if isinstance(obj, CPUDispatcher):
                if obj.py_func.__module__ == GENERIC:
                    found[name] = inspect.getsource(obj.py_func)
                todo.append(obj)
            elif scope is generic and isinstance(obj, int | float) and not isinstance(obj, bool):
                found[name] = repr(obj)
    text = "".join(f"{k}\n{v}\n" for k, v in sorted(found.items()))
    return hashlib.sha256(text.encode()).hexdigest(), sorted(found)


@pytest.mark.parametrize(
    "module_name", ["solver.rings.kernels", "solver.bearings.kernels", "solver.skirt.kernels"]
)
def test_a_package_kernels_hash_of_the_generic_kernels_it_calls_is_current(
    module_name: str,
) -> None:
    digest, names = generic_source_hash(module_name)
    assert names, "the kernels call no generic kernel: drop GENERIC_SOURCE"
    recorded = importlib.import_module(module_name).GENERIC_SOURCE
    assert recorded == digest, (
        f"{GENERIC} changed under {module_name} ({', '.join(names)}), whose numba cache "
        f'does not see it: set GENERIC_SOURCE = "{digest}" in {module_name}'
    )


def test_the_hash_follows_a_change_of_a_generic_kernel(monkeypatch: pytest.MonkeyPatch) -> None:
    before, _ = generic_source_hash("solver.rings.kernels")
    lubrication = importlib.import_module(GENERIC)
    monkeypatch.setattr(lubrication, "MAX_ITER", 99)
    after, _ = generic_source_hash("solver.rings.kernels")
    assert after != before
