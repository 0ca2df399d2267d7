#!/usr/bin/env python3
"""ctest python.stubs: python/learn2drive.pyi (the installed type stubs) against the built module.

Every public name of the module and of each of its classes must be in the stub and the other way
round; every function's and method's parameter names, which of them have defaults, the defaults'
values, and the types pybind11 states (float, str, dict[str, float], a learn2drive class; not
`object`, which the number-or-TypeError arguments show) must agree with the signature pybind11 writes
into the docstring (each overload of an overloaded one). Properties must be properties in the stub,
read-write ones plain annotated attributes, static methods static methods. Then the comparison is
run on broken copies of the stub and must find each fault, so the test can fail.

usage: stubs_test.py STUB.pyi   (the built module first on PYTHONPATH)
"""
import ast
import re
import sys

import learn2drive as mod


def split_top_level(text):
    """Splits 'a: int = 1, b: Dict[str, float] = {}' at commas outside brackets and quotes."""
    parts, depth, quote, current = [], 0, None, ""
    for ch in text:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(current.strip())
            current = ""
            continue
        current += ch
    if current.strip():
        parts.append(current.strip())
    return parts


def normalise_type(text):
    text = text.replace("learn2drive.", "")
    for old, new in (("List[", "list["), ("Dict[", "dict["), ("Tuple[", "tuple[")):
        text = text.replace(old, new)
    return text.strip()


def outer(text):
    return text.split("[", 1)[0].strip()


def check_type(where, module_type, stub_type, errors):
    """A type pybind11 states against the stub's annotation. `object` is the number-or-TypeError
    argument (the number() helper of the module): the stub must say SupportsFloat. A container whose
    element types pybind11 does not state (tuple, list[dict]) is compared by its outer type only."""
    if not module_type:
        return
    if module_type == "object":
        if stub_type != "SupportsFloat":
            errors.append(f"{where}: a number argument in the module (object), {stub_type or 'no type'} in the stub")
        return
    if re.search(r"\b(dict|list|tuple)\b(?!\[)", module_type):
        if outer(module_type) != outer(stub_type):
            errors.append(f"{where}: type {module_type} in the module, {stub_type or 'no type'} in the stub")
        return
    if module_type != stub_type:
        errors.append(f"{where}: type {module_type} in the module, {stub_type or 'no type'} in the stub")


def property_type(prop):
    """The return type pybind11 writes into a property's getter docstring: '(arg0: X) -> float'."""
    first = ((prop.fget.__doc__ if prop.fget else "") or "").strip().splitlines()
    m = re.match(r"^\(.*\) -> (.*)$", first[0]) if first else None
    return normalise_type(m.group(1)) if m else ""


def pybind_signatures(obj, name):
    """[(params [(name, type, default or None)], return type)] from a pybind11 docstring."""
    doc = getattr(obj, "__doc__", "") or ""
    sigs = []
    pattern = re.compile(r"^(?:\d+\. )?" + re.escape(name) + r"\((.*)\) -> (.*)$")
    for line in doc.splitlines():
        m = pattern.match(line.strip())
        if not m or m.group(1) == "*args, **kwargs":
            continue
        params = []
        for part in split_top_level(m.group(1)):
            head, _, default = part.partition(" = ")
            pname, _, ptype = head.partition(": ")
            params.append((pname.strip(), normalise_type(ptype), default.strip() if default else None))
        sigs.append((params, normalise_type(m.group(2))))
    return sigs


def stub_signature(fn, where, errors):
    if fn.args.vararg or fn.args.kwonlyargs or fn.args.kwarg:
        errors.append(f"{where}: *args, keyword-only or **kwargs parameters in the stub, none in the module")
    args = fn.args.posonlyargs + fn.args.args
    defaults = [None] * (len(args) - len(fn.args.defaults)) + [ast.unparse(d) for d in fn.args.defaults]
    params = [(a.arg, ast.unparse(a.annotation) if a.annotation else "", d) for a, d in zip(args, defaults)]
    return params, ast.unparse(fn.returns) if fn.returns else ""


def decorators(fn):
    return {ast.unparse(d) for d in fn.decorator_list}


def compare_function(where, obj, name, stub_fns, errors):
    """stub_fns: the stub's FunctionDefs of this name (more than one for @overload)."""
    sigs = pybind_signatures(obj, name)
    if not sigs:
        errors.append(f"{where}: no pybind11 signature found in its docstring")
        return
    stubs = [stub_signature(f, where, errors) for f in stub_fns]
    if len(stub_fns) > 1 and not all("overload" in decorators(f) for f in stub_fns):
        errors.append(f"{where}: {len(stub_fns)} definitions in the stub, not each an @overload")
    if len(stubs) != len(sigs):
        errors.append(f"{where}: {len(sigs)} signature(s) in the module, {len(stubs)} in the stub")
        return
    for (params, ret), (sparams, sret) in zip(sigs, stubs):
        if [p[0] for p in params] != [p[0] for p in sparams]:
            errors.append(f"{where}: parameters {[p[0] for p in params]} in the module, {[p[0] for p in sparams]} in the stub")
            continue
        for (pname, ptype, pdefault), (_, stype, sdefault) in zip(params, sparams):
            if pname == "self":
                continue
            if (pdefault is None) != (sdefault is None) or (pdefault is not None and pdefault != sdefault):
                errors.append(f"{where}({pname}): default {pdefault} in the module, {sdefault} in the stub")
            check_type(f"{where}({pname})", ptype, stype, errors)
        check_type(f"{where} returns", ret, sret, errors)


def public(names):
    return {n for n in names if not n.startswith("_")}


def compare_class(cls, node, errors):
    where = f"class {node.name}"
    bases = [b.__name__ for b in cls.__bases__ if b.__module__ == mod.__name__ or issubclass(b, BaseException)]
    stub_bases = [ast.unparse(b) for b in node.bases]
    if bases != stub_bases:
        errors.append(f"{where}: bases {bases} in the module, {stub_bases} in the stub")
    members = {}
    for item in node.body:
        if isinstance(item, ast.FunctionDef):
            members.setdefault(item.name, []).append(item)
        elif isinstance(item, ast.AnnAssign):
            members.setdefault(item.target.id, []).append(item)
    own = public(vars(cls))
    if public(members) != own:
        errors.append(f"{where}: members only in the module {sorted(own - public(members))}, "
                      f"only in the stub {sorted(public(members) - own)}")
    for name in sorted(own & public(members)):
        raw = vars(cls)[name]
        stub = members[name]
        if isinstance(raw, property):
            want = "read-write attribute" if raw.fset is not None else "read-only property"
            got = "read-write attribute" if isinstance(stub[0], ast.AnnAssign) else (
                "read-only property" if "property" in decorators(stub[0]) else "method")
            if want != got:
                errors.append(f"{where}.{name}: a {want} in the module, a {got} in the stub")
            elif got == "read-write attribute":
                check_type(f"{where}.{name}", property_type(raw), ast.unparse(stub[0].annotation), errors)
            else:
                check_type(f"{where}.{name}", property_type(raw), ast.unparse(stub[0].returns) if stub[0].returns else "", errors)
            continue
        if not isinstance(stub[0], ast.FunctionDef):
            errors.append(f"{where}.{name}: a method in the module, an attribute in the stub")
            continue
        if isinstance(raw, staticmethod) != ("staticmethod" in decorators(stub[0])):
            errors.append(f"{where}.{name}: static in one of the module and the stub only")
        compare_function(f"{where}.{name}", getattr(cls, name), name, stub, errors)
    if not issubclass(cls, BaseException):
        has_init = bool(pybind_signatures(cls.__init__, "__init__"))
        if has_init and "__init__" not in members:
            errors.append(f"{where}: a constructor in the module, none in the stub")
        elif "__init__" in members:
            compare_function(f"{where}.__init__", cls.__init__, "__init__", members["__init__"], errors)


def compare(stub_text):
    errors = []
    tree = ast.parse(stub_text)
    top = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.setdefault(node.name, []).append(node)
        elif isinstance(node, ast.AnnAssign):
            top.setdefault(node.target.id, []).append(node)
    module_names = public(dir(mod)) | {"__version__"}
    stub_names = public(top) | ({"__version__"} & set(top))
    if module_names != stub_names:
        errors.append(f"module: names only in the module {sorted(module_names - stub_names)}, "
                      f"only in the stub {sorted(stub_names - module_names)}")
    for name in sorted(module_names & stub_names):
        obj = getattr(mod, name)
        node = top[name][0]
        if isinstance(obj, type):
            if not isinstance(node, ast.ClassDef):
                errors.append(f"{name}: a class in the module, not in the stub")
            else:
                compare_class(obj, node, errors)
        elif callable(obj):
            if not isinstance(node, ast.FunctionDef):
                errors.append(f"{name}: a function in the module, not in the stub")
            else:
                compare_function(name, obj, name, top[name], errors)
        elif not isinstance(node, ast.AnnAssign) or ast.unparse(node.annotation) != type(obj).__name__:
            errors.append(f"{name}: a {type(obj).__name__} in the module, not so annotated in the stub")
    return errors


def main():
    stub_text = open(sys.argv[1], encoding="utf-8").read()
    errors = compare(stub_text)
    if errors:
        print("python.stubs: FAIL: the stub does not match the module:\n  " + "\n  ".join(errors), file=sys.stderr)
        return 1
    # The comparison finds what it must: broken copies of the stub.
    broken = {
        "a renamed parameter": stub_text.replace("def step(self, gap_m: SupportsFloat, speed_mps", "def step(self, gap: SupportsFloat, speed_mps", 1),
        "a changed default": stub_text.replace("margin_m: SupportsFloat = 2.0", "margin_m: SupportsFloat = 3.0", 1),
        "a wrong property type": stub_text.replace("def dt_s(self) -> float", "def dt_s(self) -> int", 1),
        "a number argument typed float": stub_text.replace("dt_s: SupportsFloat) -> float:", "dt_s: float) -> float:", 1),
        "an extra *args": stub_text.replace("def reset(self) -> None", "def reset(self, *args: float) -> None", 1),
        "a missing constructor": stub_text.replace("    def __init__(self) -> None: ...\n    def reset(self) -> None: ...", "    def reset(self) -> None: ...", 1),
        "a missing method": stub_text.replace("class LstmState:\n    def __init__(self) -> None: ...\n    def reset(self) -> None: ...",
                                              "class LstmState:\n    def __init__(self) -> None: ...", 1),
    }
    for what, text in broken.items():
        if text == stub_text:
            print(f"python.stubs: FAIL: could not make a stub with {what} (the stub's text changed?)", file=sys.stderr)
            return 1
        if not compare(text):
            print(f"python.stubs: FAIL: a stub with {what} was not found wrong", file=sys.stderr)
            return 1
    print(f"python.stubs: OK: {len(public(dir(mod)))} public names, the stub matches; {len(broken)} broken stubs found wrong")
    return 0


if __name__ == "__main__":
    sys.exit(main())
