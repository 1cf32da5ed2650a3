"""Every public name of the ringtune package is documented: help() on it is a reference.

A function or method documents each of its parameters (under "Parameters"), what it returns
("Returns") and what it raises ("Raises"); a class and a property have a docstring of their
own; the module's docstring names each constant.
"""
import inspect
import re

import pytest

import ringtune

PUBLIC = sorted(ringtune.__all__)


def parameters(obj):
    """The parameter names of a Python function or a pybind11 one (from its signature line)."""
    try:
        return [p for p in inspect.signature(obj).parameters if p != "self"]
    except (TypeError, ValueError):
        first = (obj.__doc__ or "").lstrip().splitlines()[0]
        m = re.match(r"^\w+\((.*)\)\s*->", first)
        assert m, "no signature line in %r" % first
        names = [a.split(":")[0].strip() for a in m.group(1).split(",") if a.strip()]
        return [n for n in names if n != "self"]


def check_callable(qualname, obj):
    doc = inspect.getdoc(obj) or ""
    assert len(doc) > 60, "%s has no docstring" % qualname
    params = parameters(obj)
    for section in ["Returns", "Raises"] + (["Parameters"] if params else []):
        assert re.search(r"^%s\n-{3,}$" % section, doc, re.M), \
            "%s: no %s section\n%s" % (qualname, section, doc)
    body = doc.split("Parameters\n", 1)[-1]
    for p in params:
        assert re.search(r"^%s\b.*:" % re.escape(p), body, re.M), \
            "%s: parameter %s is not described" % (qualname, p)
    raises = doc.split("Raises\n", 1)[1]
    assert re.search(r"\w", raises.split("\n", 2)[-1]), "%s: empty Raises" % qualname


def public_callables():
    for name in PUBLIC:
        obj = getattr(ringtune, name)
        if inspect.isclass(obj):
            continue
        if callable(obj):
            yield "ringtune." + name, obj
    for name, member in vars(ringtune.Config).items():
        if not name.startswith("_") and callable(member) and not isinstance(member, property):
            yield "ringtune.Config." + name, getattr(ringtune.Config, name)


@pytest.mark.parametrize("qualname,obj", list(public_callables()), ids=lambda x: str(x))
def test_every_public_function_documents_its_parameters_returns_and_raises(qualname, obj):
    check_callable(qualname, obj)


@pytest.mark.parametrize("name", [n for n in PUBLIC if inspect.isclass(getattr(ringtune, n))])
def test_every_public_class_has_a_docstring_of_its_own(name):
    cls = getattr(ringtune, name)
    doc = cls.__doc__ or ""
    assert len(doc.strip()) > 30, name
    # Not the inherited one (ValueError's, OSError's or object's).
    for base in cls.__mro__[1:]:
        assert doc != base.__doc__, "%s has %s's docstring" % (name, base.__name__)


def test_every_property_of_config_has_a_docstring():
    props = [n for n, m in vars(ringtune.Config).items() if isinstance(m, property)]
    assert set(props) >= {"name", "resolved", "gains", "scenarios", "objectives"}
    for n in props:
        assert len((getattr(ringtune.Config, n).__doc__ or "").strip()) > 20, n


def test_the_module_docstring_names_every_constant():
    doc = ringtune.__doc__
    for name in PUBLIC + ["__version__", "git_hash"]:
        obj = getattr(ringtune, name)
        if not callable(obj):
            assert name in doc, name


def test_help_of_config_tune_is_a_reference():
    text = ringtune.Config.tune.__doc__
    for word in ["Parameters", "budget", "seed", "threads", "progress", "Returns", "partial",
                 "Raises", "KeyboardInterrupt"]:
        assert word in text, word
    import pydoc
    rendered = pydoc.render_doc(ringtune.Config.tune, renderer=pydoc.plaintext)
    assert "Runs the tuning search" in rendered and "Raises" in rendered
