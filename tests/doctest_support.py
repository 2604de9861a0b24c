"""What the three doctest files share: running a module's Examples, and its public objects.

``tests/test_doctests.py`` (theory and numerics), ``tests/test_doctests_sph.py`` (SPH,
sweep, ledger) and ``tests/test_doctests_claims.py`` (the claims modules, the CLI) each
list their modules and call these.
"""
import doctest
import importlib
import inspect

#: the options of every Examples run: results are rounded or compared, so no float-repr
#: option is needed
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def check_examples_run(name, capsys):
    """Run every Example of module ``name`` (stdlib doctest); fail with the report."""
    module = importlib.import_module(name)
    tests = [t for t in doctest.DocTestFinder().find(module) if t.examples]
    assert tests, f"{name} has no Examples to run"
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    for test in tests:
        runner.run(test)
    report = capsys.readouterr().out
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed:\n{report}"


def public_objects(name):
    """The functions and classes of ``name.__all__`` defined in that module (a re-export
    is documented where it is defined; constants carry no example)."""
    module = importlib.import_module(name)
    for attr in module.__all__:
        obj = getattr(module, attr)
        if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == name:
            yield attr, obj


def without_examples(name):
    """The public objects of ``name`` (:func:`public_objects`) with no ``>>>``."""
    return [attr for attr, obj in public_objects(name) if ">>>" not in (obj.__doc__ or "")]


def check_public_objects_have_examples(name):
    """Module ``name`` defines something public, and every public object shows an example."""
    assert list(public_objects(name)), f"{name} defines nothing public"
    missing = without_examples(name)
    assert not missing, f"no Examples in {name}: {missing}"
