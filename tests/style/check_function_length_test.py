#!/usr/bin/env python3
"""Self-test of tools/check_function_length.py on files it writes: it must find a long function
in each form it claims to read (free function, member, constructor with an initialiser list,
lambda at namespace scope, function in a class body), accept one with a `// Long because:` reason,
leave short ones, control flow, classes, namespaces, literals and comments alone, and exit 1 while
an offender remains. Usage: check_function_length_test.py PATH_TO_CHECKER"""
import os
import subprocess
import sys
import tempfile

BODY = "    x += 1;\n" * 85  # 85 lines: over the 80-line limit with any signature


def case(tmp, name, text):
    os.makedirs(os.path.join(tmp, "src"), exist_ok=True)
    with open(os.path.join(tmp, "src", name), "w") as f:
        f.write(text)


def main(checker):
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        case(tmp, "long.cpp", "#include <string>\nnamespace a {\nint free_long(int x) {\n" + BODY + "    return x;\n}\n}\n")
        case(tmp, "member.cpp", "int Foo::member_long(int x) const {\n" + BODY + "    return x;\n}\n")
        case(tmp, "ctor.cpp", "Foo::Foo(int x)\n    : a_(x), b_{x} {\n" + BODY + "}\n")
        case(tmp, "lambda.cpp", "namespace {\nconst auto lambda_long = [](int x) {\n" + BODY + "    return x;\n};\n}\n")
        case(tmp, "inclass.h", "struct S {\n    void in_class() {\n" + BODY + "    }\n};\n")
        case(tmp, "reasoned.cpp", "// What it does.\n// Long because: a table of options.\nint reasoned(int x) {\n"
             + BODY + "    return x;\n}\n")
        case(tmp, "short.cpp", "int short_one(int x) {\n    if (x) {\n        return 1;\n    }\n    return 0;\n}\n"
             "struct Big {\n" + "    int f;\n" * 90 + "};\n"
             "const char* text = \"{ not a brace\";  // { nor this\n/* { */\n"
             "namespace n {\n" + "int g();\n" * 90 + "}\n")
        r = subprocess.run([sys.executable, checker, tmp, "src"], capture_output=True, text=True)
        out = r.stdout
        if r.returncode != 1:
            failures.append(f"exit {r.returncode}, expected 1")
        for name in ["free_long", "Foo::member_long", "Foo::Foo", "lambda", "in_class"]:
            if f": {name}, " not in out:
                failures.append(f"{name} not reported")
        for name in ["reasoned", "short_one", "Big", "g,"]:
            if f": {name}" in out:
                failures.append(f"{name} reported")
        if "5 function(s) over 80 lines without a reason, 1 with one" not in out:
            failures.append("wrong totals")
        # Once every long one states a reason, the check passes.
        for name in ["long.cpp", "member.cpp", "ctor.cpp", "lambda.cpp", "inclass.h"]:
            os.remove(os.path.join(tmp, "src", name))
        r2 = subprocess.run([sys.executable, checker, tmp, "src"], capture_output=True, text=True)
        if r2.returncode != 0:
            failures.append(f"exit {r2.returncode} with only a reasoned function left: {r2.stdout}")
    if failures:
        print("check_function_length_test: " + "; ".join(failures) + "\n" + out, file=sys.stderr)
        return 1
    print("check_function_length_test: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
