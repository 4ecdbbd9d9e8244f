"""The type stubs (covsim/*.pyi, read with ast) against the module as it runs: every public module
of the package has a stub; every public name of a module is in its stub and every stub name in
the module; a class has the same public members as its stub, read-only properties as read-only
ones; every function and method has its stub's parameters (names, order, keyword-only, with a
default or not), read with inspect.signature from Python functions and from the signature
pybind11 writes atop a compiled one's docstring; and every stub parameter and return is
annotated. A name added to the module without its stub fails here."""

import ast
import importlib
import inspect
import pathlib
import pkgutil
import re
import sys
import textwrap
import types

import covsim
import pytest
from conftest import kinematic_scene

# Attributes set on each raised instance (module.cpp): in the stub, not in the class's dir().
INSTANCE_ATTRIBUTES = {
    "covsim.ControllerError": {"robot", "step"},
    "covsim.env.Box": {"low", "high", "shape", "dtype", "np_random"},
    "covsim.env.CoverageEnv": {"reward", "neighbours", "u_max", "omega_max", "render_mode",
                               "possible_agents", "agents", "fields", "sim", "episode_seed"},
    "covsim.env.CoverageGymEnv": {"env", "robot", "render_mode", "observation_space",
                                  "action_space"},
}
# The protocol methods a stub declares when a class of the package defines them: what `with`,
# calls, iteration and indexing check; other dunders (__repr__) are object's for a checker.
PROTOCOL = {"__init__", "__call__", "__enter__", "__exit__", "__iter__", "__next__", "__len__",
            "__getitem__", "__setitem__", "__contains__"}


def public_modules(package):
    """The package and its submodules whose names do not start with _."""
    path = pathlib.Path(package.__file__).parent
    return [package.__name__] + [f"{package.__name__}.{m.name}"
                                 for m in pkgutil.iter_modules([str(path)])
                                 if not m.name.startswith("_")]


def stub_path(module):
    if hasattr(module, "__path__"):
        return pathlib.Path(module.__path__[0]) / "__init__.pyi"
    return pathlib.Path(module.__file__).parent / (module.__name__.rpartition(".")[2] + ".pyi")


def is_public(name):
    return not name.startswith("_") or name == "__version__"


def runtime_names(module, package):
    """Its __all__ (or, without one, its own public names) and __version__; submodules have
    stubs of their own."""
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n, v in vars(module).items() if is_public(n)
                 and getattr(v, "__module__", package).startswith(package)]
    names = set(names) | ({"__version__"} & set(vars(module)))
    return {n for n in names if not isinstance(getattr(module, n), types.ModuleType)}


def stub_entries(body):
    """{name: [nodes]} of a stub module's or class's body: defs (several for overloads),
    classes, annotated or assigned names and `from x import y as y` re-exports."""
    entries = {}
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            entries.setdefault(node.name, []).append(node)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            entries.setdefault(node.target.id, []).append(node)
        elif isinstance(node, ast.Assign):
            for target in node.targets:
                if isinstance(target, ast.Name):
                    entries.setdefault(target.id, []).append(node)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            for alias in node.names:
                if alias.asname is not None and alias.asname == alias.name:
                    entries.setdefault(alias.asname, []).append(node)
    return entries


def decorators(node):
    return {ast.unparse(d) for d in getattr(node, "decorator_list", [])}


def split_top_level(text):
    """Splits a pybind11 parameter list at its commas outside brackets and quotes."""
    parts, depth, quote, start = [], 0, None, 0
    for i, c in enumerate(text):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c in "([{<":
            depth += 1
        elif c in ")]}>":
            depth -= 1
        elif c == "," and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    if text[start:].strip():
        parts.append(text[start:].strip())
    return parts


def pybind11_signatures(func, name):
    """The parameters of each signature pybind11 wrote atop func's docstring (one per
    overload), as signature_of gives them."""
    doc = func.__doc__ or ""
    pattern = rf"^(\d+\. )?{re.escape(name)}\((.*)\) -> "
    found = [m for m in (re.match(pattern, line) for line in doc.splitlines()) if m]
    if "Overloaded function." in doc:
        found = [m for m in found if m.group(1)]
    if not found:
        raise AssertionError(f"{name}: neither inspect nor a pybind11 docstring signature "
                             f"gives its parameters: {doc[:80]!r}")
    signatures = []
    for m in found:
        params, kind = [], "positional"
        for part in split_top_level(m.group(2)):
            if part == "*":
                kind = "keyword"
            elif part == "/":
                params = [(n, "positional_only", d) for n, _, d in params]
            elif part.startswith("**"):
                params.append((part[2:].split(":")[0].strip(), "var_keyword", False))
            elif part.startswith("*"):
                params.append((part[1:].split(":")[0].strip(), "var_positional", False))
                kind = "keyword"
            else:
                param = re.match(r"(\w+)\s*(:[^=]*)?(=.*)?$", part)
                params.append((param.group(1), kind, param.group(3) is not None))
        signatures.append(params)
    return signatures


KINDS = {inspect.Parameter.POSITIONAL_ONLY: "positional_only",
         inspect.Parameter.POSITIONAL_OR_KEYWORD: "positional",
         inspect.Parameter.KEYWORD_ONLY: "keyword",
         inspect.Parameter.VAR_POSITIONAL: "var_positional",
         inspect.Parameter.VAR_KEYWORD: "var_keyword"}


def runtime_signatures(func, name):
    """[(name, kind, has_default)] per signature of a runtime function (one, or pybind11's
    overloads)."""
    try:
        sig = inspect.signature(func)
    except ValueError:
        return pybind11_signatures(func, name)
    return [[(p.name, KINDS[p.kind], p.default is not p.empty) for p in sig.parameters.values()]]


def stub_signature(node):
    a = node.args
    positional = [(p.arg, "positional_only") for p in a.posonlyargs] + [
        (p.arg, "positional") for p in a.args]
    defaulted = len(positional) - len(a.defaults)
    params = [(n, k, i >= defaulted) for i, (n, k) in enumerate(positional)]
    if a.vararg:
        params.append((a.vararg.arg, "var_positional", False))
    params += [(p.arg, "keyword", d is not None) for p, d in zip(a.kwonlyargs, a.kw_defaults)]
    if a.kwarg:
        params.append((a.kwarg.arg, "var_keyword", False))
    return params


def compare_function(where, func, nodes, problems):
    defs = [n for n in nodes if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
    if not defs:
        problems.append(f"{where} is a function, but its stub is not a def")
        return
    overloads = [n for n in defs if decorators(n) & {"overload", "typing.overload"}]
    stub = sorted(map(stub_signature, overloads or defs[:1]))
    runtime = sorted(runtime_signatures(func, where.rpartition(".")[2]))
    if stub != runtime:
        problems.append(f"{where}: the stub's parameters {stub} are not the module's {runtime}")


def runtime_members(cls, package):
    """The public and protocol members the package's classes in cls's MRO define (the most
    derived one's), without CPython's slot wrappers (the __init__ of a class with no
    constructor)."""
    members = {}
    for klass in reversed(cls.__mro__):
        if not klass.__module__.startswith(package):
            continue
        for name, value in vars(klass).items():
            if (is_public(name) or name in PROTOCOL) and not isinstance(
                    value, types.WrapperDescriptorType):
                members[name] = value
    return members


def compare_class(where, cls, node, package, problems):
    if not isinstance(node, ast.ClassDef):
        problems.append(f"{where} is a class, but its stub is not one")
        return
    runtime = runtime_members(cls, package)
    instance = INSTANCE_ATTRIBUTES.get(where, set())
    stub = {n: v for n, v in stub_entries(node.body).items() if is_public(n) or n in PROTOCOL}
    for name in sorted(set(runtime) - set(stub)):
        problems.append(f"{where}.{name} is not in the stub")
    for name in sorted(instance - set(stub)):
        problems.append(f"{where}.{name} (set on each instance) is not in the stub")
    for name in sorted(set(stub) - set(runtime) - instance):
        problems.append(f"{where}.{name} is in the stub, not in the class")
    for name in sorted(set(runtime) & set(stub)):
        value, nodes = runtime[name], stub[name]
        is_property = any("property" in decorators(n) for n in nodes)
        has_setter = any(f"{name}.setter" in decorators(n) for n in nodes)
        is_attribute = any(isinstance(n, (ast.AnnAssign, ast.Assign)) for n in nodes)
        if isinstance(value, property):
            if value.fset is None and not is_property:
                problems.append(f"{where}.{name} is a read-only property: the stub's should "
                                "be a @property without a setter")
            elif value.fset is None and has_setter:
                problems.append(f"{where}.{name} is read-only, but its stub has a setter")
            elif value.fset is not None and not (has_setter or is_attribute):
                problems.append(f"{where}.{name} can be set, but its stub is read-only")
        elif callable(value):
            compare_function(f"{where}.{name}", getattr(cls, name), nodes, problems)
        elif not is_attribute:
            problems.append(f"{where}.{name} is an attribute, but its stub is not one")


def unannotated(tree):
    """Stub defs with a parameter (but self or cls) or return left without a type."""
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        a = node.args
        params = a.posonlyargs + a.args + a.kwonlyargs + [p for p in (a.vararg, a.kwarg) if p]
        missing = [p.arg for p in params if p.annotation is None and p.arg not in ("self", "cls")]
        if node.returns is None:
            missing.append("return")
        if missing:
            out.append(f"{node.name} (line {node.lineno}): {', '.join(missing)}")
    return out


def stub_problems(module_name, package):
    """Everything in which the module and its stub disagree, as sentences."""
    module = importlib.import_module(module_name)
    path = stub_path(module)
    if not path.is_file():
        return [f"{module_name} has no stub: {path} is missing"]
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    problems = [f"{path}: no type for {d}" for d in unannotated(tree)]
    entries = stub_entries(tree.body)
    stub = {n for n in entries if is_public(n)}
    runtime = runtime_names(module, package)
    for name in sorted(runtime - stub):
        problems.append(f"{module_name}.{name} is not in {path.name}")
    for name in sorted(stub - runtime):
        problems.append(f"{module_name}.{name} is in {path.name}, not in the module")
    if "__all__" in entries and hasattr(module, "__all__"):
        stub_all = ast.literal_eval(entries["__all__"][0].value)
        if sorted(stub_all) != sorted(module.__all__):
            problems.append(f"{path.name}'s __all__ {stub_all} is not the module's "
                            f"{module.__all__}")
    for name in sorted(runtime & stub):
        value, node = getattr(module, name), entries[name][0]
        if inspect.isclass(value):
            compare_class(f"{module_name}.{name}", value, node, package, problems)
        elif callable(value):
            compare_function(f"{module_name}.{name}", value, entries[name], problems)
    return problems


def stale_stubs(package):
    """Stub files of the package with no module beside them."""
    path = pathlib.Path(package.__file__).parent
    modules = {m.name for m in pkgutil.iter_modules([str(path)])}
    return [p.name for p in path.glob("*.pyi") if p.stem != "__init__" and p.stem not in modules]


@pytest.mark.parametrize("module_name", public_modules(covsim))
def test_stub_matches_the_module(module_name):
    assert stub_problems(module_name, "covsim") == []


def test_every_stub_is_of_a_module():
    assert stale_stubs(covsim) == []


def test_package_holds_every_file_of_its_sources(source_dir):
    # A module left out of the build tree's package would escape the checks above.
    sources = source_dir / "src" / "python" / "covsim"
    package = pathlib.Path(covsim.__file__).parent
    assert {p.name for p in sources.iterdir() if p.is_file()} <= {
        p.name for p in package.iterdir()}


def test_controller_error_sets_what_its_stub_declares():
    # The one thing the stub declares that dir() cannot show: a raised error's robot and step.
    class Raises:
        def command(self, obs):
            raise ValueError("no")

    sim = covsim.Simulation(kinematic_scene([[5, 5, 0]]))
    sim.set_controller(Raises())
    with pytest.raises(covsim.ControllerError) as info:
        sim.step()
    assert {n: type(getattr(info.value, n)) for n in INSTANCE_ATTRIBUTES[
        "covsim.ControllerError"]} == {"robot": int, "step": int}


# The check itself, on a package made for it: what it must flag when a helper adds a method or
# a module and forgets its stub.
@pytest.fixture
def fake_package(tmp_path, monkeypatch):
    root = tmp_path / "fakepkg"
    root.mkdir()
    (root / "__init__.py").write_text(textwrap.dedent("""\
        __all__ = ["Sim", "load"]
        __version__ = "1.0"
        class Sim:
            def step(self, n=1): pass
            def set_commands(self, commands, *, robots=None): pass
            @property
            def t(self): return 0.0
        def load(path, overrides=None): pass
        """))
    (root / "__init__.pyi").write_text(textwrap.dedent("""\
        __all__ = ["Sim", "load"]
        __version__: str
        class Sim:
            def step(self, n: int = 1) -> bool: ...
            t: float
        def load(file: str, overrides: object = None) -> None: ...
        """))
    (root / "env.py").write_text("class Env:\n    pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield importlib.import_module("fakepkg")
    for name in [n for n in sys.modules if n == "fakepkg" or n.startswith("fakepkg.")]:
        del sys.modules[name]


def test_check_flags_a_method_a_parameter_a_property_and_a_module_without_stubs(fake_package):
    assert stub_problems("fakepkg", "fakepkg") == [
        "fakepkg.Sim.set_commands is not in the stub",
        "fakepkg.Sim.t is a read-only property: the stub's should be a @property without a "
        "setter",
        "fakepkg.load: the stub's parameters [[('file', 'positional', False), ('overrides', "
        "'positional', True)]] are not the module's [[('path', 'positional', False), "
        "('overrides', 'positional', True)]]",
    ]
    assert public_modules(fake_package) == ["fakepkg", "fakepkg.env"]
    assert stub_problems("fakepkg.env", "fakepkg") == [
        f"fakepkg.env has no stub: {pathlib.Path(fake_package.__file__).parent / 'env.pyi'} "
        "is missing"]


def test_pybind11_signatures_are_read_with_keyword_only_and_overloads():
    def compiled():
        pass

    compiled.__doc__ = ("f(*args, **kwargs)\nOverloaded function.\n\n"
                        "1. f(self: m.C, x: Dict[str, int] = {'a': 1, 'b': 2}) -> None\n\n"
                        "2. f(self: m.C, *, out: Optional[str] = None, n: int) -> int\n")
    assert pybind11_signatures(compiled, "f") == [
        [("self", "positional", False), ("x", "positional", True)],
        [("self", "positional", False), ("out", "keyword", True), ("n", "keyword", False)]]
