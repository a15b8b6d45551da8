"""The run file's names agree in C++ (io/run_schema.hpp) and Python (apps/figures/run_schema.py).

Every constant kFooBar of the header must be FOO_BAR in the module with the same value, every
upper-case string of the module must be in the header, and no figure script spells an absolute
group path ("/final", "analysis", ...) itself: they take them from run_schema.py.
Usage: /usr/bin/python3 tests/check_run_schema.py SOURCE_DIR
"""
import ast
import importlib.util
import os
import re
import sys

sys.dont_write_bytecode = True


def python_name(cpp_name):
    """kFinalContacts -> FINAL_CONTACTS, kFitHSError -> FIT_HS_ERROR."""
    n = cpp_name[1:]
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", n).upper()


def main():
    src = sys.argv[1]
    header = open(os.path.join(src, "io", "run_schema.hpp")).read()
    cpp = {python_name(k): v for k, v in re.findall(r'inline constexpr const char\* (k\w+) = "([^"]*)";', header)}
    spec = importlib.util.spec_from_file_location("run_schema", os.path.join(src, "apps", "figures", "run_schema.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    py = {k: v for k, v in vars(module).items() if k.isupper() and isinstance(v, str)}
    problems = []
    if len(cpp) < 50:
        problems.append(f"only {len(cpp)} names read from io/run_schema.hpp: the pattern no longer matches")
    for k, v in sorted(cpp.items()):
        if k not in py:
            problems.append(f"{k} = {v!r} is in io/run_schema.hpp but not in apps/figures/run_schema.py")
        elif py[k] != v:
            problems.append(f"{k}: {v!r} in io/run_schema.hpp, {py[k]!r} in apps/figures/run_schema.py")
    for k, v in sorted(py.items()):
        if k not in cpp:
            problems.append(f"{k} = {v!r} is in apps/figures/run_schema.py but not in io/run_schema.hpp")
    # Group paths, spelled in a figure script instead of taken from the module.
    groups = {v for v in cpp.values() if v.startswith("/") and v != "/"}
    groups |= {g[1:] for g in groups}  # h5py takes them relative to the root too
    folder = os.path.join(src, "apps", "figures")
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".py") or name == "run_schema.py":
            continue
        tree = ast.parse(open(os.path.join(folder, name)).read(), name)
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in groups:
                problems.append(f"apps/figures/{name}:{node.lineno}: spells {node.value!r}; take it from run_schema.py")
    for p in problems:
        print("FAIL:", p)
    print(f"{len(cpp)} names compared; {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
