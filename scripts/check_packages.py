#!/usr/bin/python3
"""Checks that scripts/debian_packages.txt installs everything the package calls.

Every executable that scripts/*.sh, .ci/run, CMakeLists.txt (COMMAND, find_program),
the launch files (launch/, bench/), the rostests (test/ros/*.test: rostest and their
nodes of other packages), the C++ tests (their popen/system/exec calls) and
scripts/*.py (subprocess calls) start, and every
Python module that scripts/*.py and `python3 -c` lines import, is resolved on this
machine to the Debian package that owns it (dpkg-query -S on the resolved path; modules
through /usr/bin/python3's finders, nothing imported). The check fails, naming that
package, when it is neither in the list nor in the Depends/Pre-Depends closure of the
listed packages nor in the base of a `debootstrap --variant=minbase` root (Essential: yes
and Priority: required packages, plus apt, and their closure, read from dpkg-query).
Recommends do not count: apt installs them by default, but a root with
APT::Install-Recommends=false would not have them. This catches what is present only by
accident on a build machine, like `clang++` (package clang) where the list installs
clang-14 (issue 48).
bench/*.sh and bench/*.py are checked against the list plus scripts/bench_packages.txt,
where those are installed (the benchmark's PyTorch is no part of CI).

  scripts/check_packages.py [REPO] [-v|--verbose]   exit 1 on any finding; -v: every
                                                    name, its path and its package

Run after the list is installed (`scripts/cemrl.sh test` runs it right after its install
step): a program that is not installed cannot be traced to a package. Shell scripts are
parsed (quotes, $(...), heredocs, case patterns, functions, arrays; a variable in command
position resolves through its literal assignments or ${X:-default}s); the parser checks
itself on a sample first (self_test). What it cannot see: commands written into
generated files (fuzz.sh's Makefile rules run rm and ar: base and binutils, a g++
dependency), programs named by variables with no literal value, and what the Debian
packages themselves run (their own dependencies cover that).
"""

import ast
import glob
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

# The PATH every script of ours sets first (Debian's python3 before pyenv's).
SEARCH_PATH = "/usr/bin:/bin:/usr/sbin:/sbin"
# Commands that run another command named by their arguments: how many leading
# arguments (options aside) to skip before it.
PREFIX_COMMANDS = {"exec": 0, "env": 0, "nice": 0, "nohup": 0, "xargs": 0, "sudo": 0,
                   "timeout": 1, "flock": 1, "stdbuf": 0, "setsid": 0}
# Options of those that take a separate value (timeout -s INT, -k 5).
PREFIX_OPTIONS_WITH_VALUE = {"timeout": {"-s", "-k", "--signal", "--kill-after"},
                             "flock": {"-w", "--timeout", "-E", "--conflict-exit-code"},
                             "env": {"-u", "--unset", "-C", "--chdir"}}


def bash_names(flag):
    """Bash's own builtins (-b) or keywords (-k), as the installed bash knows them."""
    out = subprocess.run(["bash", "-c", "compgen " + flag], capture_output=True, text=True,
                         check=True).stdout
    return set(out.split())


BUILTINS = bash_names("-b")
KEYWORDS = bash_names("-k")


# ---------------------------------------------------------------------------------------
# Shell: a small lexer for the bash our scripts use (quotes, $(...), backticks, heredocs,
# case patterns, arrays), enough to find the words in command position.

class Word:
    def __init__(self, text, line):
        self.text, self.line = text, line


class Op:
    def __init__(self, text, line):
        self.text, self.line = text, line


def matching(src, i, open_ch, close_ch):
    """Index just past the close_ch matching src[i] == open_ch, quote-aware."""
    depth, n = 0, len(src)
    while i < n:
        c = src[i]
        if c == "\\":
            i += 2
            continue
        if c == "'":
            i = src.index("'", i + 1) + 1 if "'" in src[i + 1:] else n
            continue
        if c == '"':
            i = skip_double(src, i + 1)
            continue
        if c == open_ch:
            depth += 1
        elif c == close_ch:
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    return n


def skip_double(src, i):
    """Index just past the closing double quote of a string starting at src[i]."""
    n = len(src)
    while i < n:
        c = src[i]
        if c == "\\":
            i += 2
            continue
        if c == '"':
            return i + 1
        if c == "$" and src.startswith("$(", i):
            i = matching(src, i + 1, "(", ")")
            continue
        if c == "`":
            j = src.find("`", i + 1)
            i = n if j < 0 else j + 1
            continue
        i += 1
    return n


def substitutions(src, start, end):
    """(offset, text) of each $(...), `...` and <(...) inside src[start:end]."""
    found, i = [], start
    while i < end:
        c = src[i]
        if c == "\\":
            i += 2
            continue
        if c == "'" and not in_double(src, start, i):
            j = src.find("'", i + 1)
            i = end if j < 0 else j + 1
            continue
        if src.startswith("$((", i):
            i = matching(src, i + 1, "(", ")")
            continue
        if src.startswith("$(", i) or src.startswith("<(", i) or src.startswith(">(", i):
            j = matching(src, i + 1, "(", ")")
            found.append((i + 2, src[i + 2:j - 1]))
            i = j
            continue
        if c == "`":
            j = src.find("`", i + 1)
            j = end if j < 0 else j
            found.append((i + 1, src[i + 1:j]))
            i = j + 1
            continue
        i += 1
    return found


def in_double(src, start, i):
    """Whether src[i] lies inside double quotes, counting from start."""
    inside, k = False, start
    while k < i:
        c = src[k]
        if c == "\\":
            k += 2
            continue
        if c == '"':
            inside = not inside
        elif c == "'" and not inside:
            j = src.find("'", k + 1)
            k = i if j < 0 else j + 1
            continue
        k += 1
    return inside


def lex(src, base_line=1):
    """Tokens of src: Word and Op; each Word's nested substitutions are lexed too and
    returned in `nested` (a list of token lists)."""
    tokens, nested, heredocs = [], [], []
    i, n = 0, len(src)

    def line_at(k):
        return base_line + src.count("\n", 0, k)

    while i < n:
        c = src[i]
        if c == "\n":
            tokens.append(Op("\n", line_at(i)))
            i += 1
            # Heredoc bodies start on the next line: skip them whole.
            for delim, strip in heredocs:
                while i < n:
                    j = src.find("\n", i)
                    j = n if j < 0 else j
                    body = src[i:j]
                    i = j + 1
                    if (body.lstrip("\t") if strip else body) == delim:
                        break
            heredocs = []
            continue
        if c in " \t":
            i += 1
            continue
        if c == "\\" and src.startswith("\\\n", i):
            i += 2
            continue
        if c == "#":
            j = src.find("\n", i)
            i = n if j < 0 else j
            continue
        if src.startswith("((", i):  # arithmetic command
            i = matching(src, i, "(", ")")
            i = matching(src, i, "(", ")") if i < n and src[i] == ")" else i
            continue
        if src.startswith("<(", i) or src.startswith(">(", i):
            # Process substitution: a word (a file name) whose inside is a command list.
            j = matching(src, i + 1, "(", ")")
            tokens.append(Word(src[i:j], line_at(i)))
            inner_tokens, inner_nested = lex(src[i + 2:j - 1], line_at(i))
            nested.append(inner_tokens)
            nested.extend(inner_nested)
            i = j
            continue
        for op in ("<<<", "<<-", "&&", "||", ";;", "|&", ">>", "<<", "&>", ">&", "<&",
                   ";", "&", "|", "(", ")", "<", ">"):
            if src.startswith(op, i):
                tokens.append(Op(op, line_at(i)))
                i += len(op)
                if op in ("<<", "<<-"):
                    m = re.match(r"[ \t]*(['\"]?)([A-Za-z_0-9]+)\1", src[i:])
                    if m:
                        heredocs.append((m.group(2), op == "<<-"))
                        i += m.end()
                break
        else:
            start = i
            while i < n and src[i] not in " \t\n;&|()<>":
                if src[i] == "\\":
                    i += 2
                elif src[i] == "'":
                    j = src.find("'", i + 1)
                    i = n if j < 0 else j + 1
                elif src[i] == '"':
                    i = skip_double(src, i + 1)
                elif src[i] == "`":
                    j = src.find("`", i + 1)
                    i = n if j < 0 else j + 1
                elif src[i] == "$" and src.startswith("$(", i):
                    i = matching(src, i + 1, "(", ")")
                elif src[i] == "$" and src.startswith("${", i):
                    i = matching(src, i + 1, "{", "}")
                elif src[i] == "=" and i + 1 < n and src[i + 1] == "(" and \
                        re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*\+?=", src[start:i + 1]):
                    i = matching(src, i + 1, "(", ")")  # array assignment
                else:
                    i += 1
            # A digit-only word glued to a redirection (2>&1) is a file descriptor.
            if i < n and src[i] in "<>" and re.fullmatch(r"[0-9]+", src[start:i]):
                continue
            tokens.append(Word(src[start:i], line_at(start)))
            for off, inner in substitutions(src, start, i):
                inner_tokens, inner_nested = lex(inner, line_at(off))
                nested.append(inner_tokens)
                nested.extend(inner_nested)
    tokens.append(Op("\n", line_at(n)))
    return tokens, nested


def unquote(word):
    """The word with its quotes removed (no expansion)."""
    out, i, n = [], 0, len(word)
    while i < n:
        c = word[i]
        if c == "\\" and i + 1 < n:
            out.append(word[i + 1])
            i += 2
        elif c == "'":
            j = word.find("'", i + 1)
            j = n if j < 0 else j
            out.append(word[i + 1:j])
            i = j + 1
        elif c == '"':
            j = skip_double(word, i + 1)
            out.append(word[i + 1:j - 1])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


ASSIGNMENT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(\[[^]]*\])?\+?=(.*)", re.S)


def shell_commands(path):
    """[(line, word, kind)] of the words in command position of a bash script; kind is
    'run' or 'probe' (command -v). Variables are resolved through their literal
    assignments or ${X:-default}s in the same file."""
    src = open(path, encoding="utf-8").read()
    tokens, nested = lex(src)
    expanded = [tokens] + nested
    functions, values = set(), {}
    # Functions: NAME ( ) ... ; variables: NAME=literal or NAME=${X:-literal}.
    for s in expanded:
        for k, t in enumerate(s):
            if isinstance(t, Word) and k + 2 < len(s) and isinstance(s[k + 1], Op) and \
                    s[k + 1].text == "(" and isinstance(s[k + 2], Op) and s[k + 2].text == ")":
                functions.add(t.text)
            if isinstance(t, Word) and k > 0 and s[k - 1].text == "function":
                functions.add(t.text)
            m = isinstance(t, Word) and ASSIGNMENT.fullmatch(t.text)
            if m:
                values.setdefault(m.group(1), []).append(m.group(3))
            if isinstance(t, Word) and t.text in ("local", "declare", "readonly", "export"):
                for u in s[k + 1:]:
                    if not isinstance(u, Word):
                        break
                    m = ASSIGNMENT.fullmatch(u.text)
                    if m:
                        values.setdefault(m.group(1), []).append(m.group(3))
    found = []
    for s in expanded:
        found.extend(commands_in(s, functions, values))
    return found


def resolve_word(text, values, depth=0):
    """Literal program names a command word can stand for ([] if none is literal)."""
    if depth > 4:
        return []
    m = re.fullmatch(r'"?\$\{?([A-Za-z_][A-Za-z0-9_]*)(\[@\]|\[0\])?\}?"?', text)
    if not m:
        word = unquote(text)
        return [] if not word or "$" in word or "`" in word else [word]
    out = []
    for value in values.get(m.group(1), []):
        if value.startswith("("):  # array: its first element
            inner = lex(value[1:-1])[0]
            words = [t.text for t in inner if isinstance(t, Word)]
            value = words[0] if words else ""
        d = re.fullmatch(r'"?\$\{[A-Za-z_][A-Za-z0-9_]*:?-([^}$]*)\}"?', value)
        if d:
            value = d.group(1)
        if value:
            out.extend(resolve_word(value, values, depth + 1))
    return [w for w in out if w]


def commands_in(tokens, functions, values):
    found = []
    cmdpos, mode, skip = True, None, 0
    case_depth, probe, prefix, prefix_args = [], False, None, 0
    redirect_next = False
    for k, t in enumerate(tokens):
        if isinstance(t, Op):
            if t.text in ("<", ">", ">>", "<<<", "&>", ">&", "<&", "<<", "<<-"):
                redirect_next = t.text not in ("<<", "<<-")  # heredoc words are eaten
                continue
            if mode == "pattern":
                if t.text == ")":
                    mode, cmdpos = None, True
                continue
            if t.text == ";;" and case_depth:
                mode = "pattern"
                continue
            if mode in ("for", "case") and t.text not in ("\n", ";"):
                continue
            if mode == "for" and t.text in ("\n", ";"):
                mode = None
            cmdpos, probe, prefix = True, probe and t.text == "||", None
            if t.text != "||":
                probe = False
            continue
        if redirect_next:
            redirect_next = False
            continue
        w = t.text
        if mode == "pattern":
            if w == "esac":
                case_depth.pop()
                mode, cmdpos = None, False
            continue
        if mode == "case":
            if w == "in":
                mode = "pattern"
            continue
        if mode == "for":
            continue
        if mode == "test":
            if w == "]]":
                mode, cmdpos = None, False
            continue
        if prefix is not None:
            # The wrapped command of exec/env/timeout/...: options, assignments and the
            # wrapper's own positional arguments first.
            if w.startswith("-"):
                if w in PREFIX_OPTIONS_WITH_VALUE.get(prefix, ()):
                    skip = 1
                continue
            if skip:
                skip -= 1
                continue
            if ASSIGNMENT.fullmatch(w) and prefix == "env":
                continue
            if prefix_args:
                prefix_args -= 1
                continue
            prefix = None
            cmdpos = True
        if probe and not cmdpos:
            if not w.startswith("-"):
                for name in resolve_word(w, values):
                    found.append((t.line, name, "probe"))
            continue
        if not cmdpos:
            continue
        if ASSIGNMENT.fullmatch(w):
            continue
        if w in KEYWORDS:
            if w == "for" or w == "select":
                mode = "for"
            elif w == "case":
                mode = "case"
                case_depth.append(True)
            elif w == "[[":
                mode = "test"
            elif w in ("esac",):
                if case_depth:
                    case_depth.pop()
            continue
        if w in functions:
            cmdpos = False
            continue
        if w == "command" and k + 1 < len(tokens) and isinstance(tokens[k + 1], Word) and \
                tokens[k + 1].text in ("-v", "-V"):
            probe, cmdpos = True, False
            continue
        # An array expansion ("${lock[@]}" of lock=(flock FILE)) carries the wrapper's
        # own arguments: the next word is the wrapped command.
        cmdpos = bool(re.fullmatch(r'"?\$\{[A-Za-z_][A-Za-z0-9_]*\[@\]\}"?', w))
        names = resolve_word(w, values)
        for name in names:
            if cmdpos:
                found.append((t.line, name, "run"))
                continue
            if name in PREFIX_COMMANDS:
                prefix, prefix_args, skip = name, PREFIX_COMMANDS[name], 0
                if name in BUILTINS:
                    continue
            if name in BUILTINS or name in functions or name in KEYWORDS:
                continue
            found.append((t.line, name, "run"))
            # apt-get install NAME...: packages the script installs for itself.
            if name in ("apt-get", "apt"):
                words = []
                for u in tokens[k + 1:]:
                    if not isinstance(u, Word):
                        break
                    words.append(unquote(u.text))
                if "install" in words:
                    for pkg in words[words.index("install") + 1:]:
                        if re.fullmatch(r"[a-z0-9][a-z0-9+.-]+", pkg):
                            found.append((t.line, pkg, "installs"))
            # python3 -c 'import x': the modules of the inline program.
            if re.fullmatch(r"(/usr/bin/)?python3[.0-9]*", name) and k + 2 < len(tokens) and \
                    tokens[k + 1].text == "-c" and isinstance(tokens[k + 2], Word):
                try:
                    tree = ast.parse(unquote(tokens[k + 2].text))
                except SyntaxError:
                    tree = None
                for _, module in imports_of(tree) if tree else []:
                    found.append((t.line, module, "module"))
        # A prefix command whose word resolves through a variable (an array "${lock[@]}")
        # wraps what follows just the same.
    return found


# ---------------------------------------------------------------------------------------
# C++ tests: the programs their popen/system/exec calls start.

CXX_STRING = re.compile(r'"((?:[^"\\\n]|\\.)*)"')


def cxx_first_program(expr, text):
    """The program a C++ command expression starts: literal pieces joined, identifiers
    and calls as placeholders; None when the first word is not literal (a program of
    this package, found through packageDir() or beside the test binary)."""
    expr = expr.strip()
    m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)(\.c_str\(\))?", expr)
    if m:  # a variable: its initialiser in the same file
        d = re.search(r"\b" + m.group(1) + r"\s*=\s*([^;]*);", text)
        return cxx_first_program(d.group(1), text) if d else None
    pieces, i = [], 0
    for lit in CXX_STRING.finditer(expr):
        if expr[i:lit.start()].strip(" +\n"):
            pieces.append("\0")
        pieces.append(lit.group(1))
        i = lit.end()
    if expr[i:].strip(" +\n"):
        pieces.append("\0")
    for word in "".join(pieces).split():
        if ASSIGNMENT.fullmatch(word):
            continue
        return None if "\0" in word or word.startswith("'") else word
    return None


def cxx_commands(path):
    text = open(path, encoding="utf-8").read()
    if not re.search(r"\b(popen|system|exec[lv]p?e?|posix_spawnp?|runCommand)\s*\(", text):
        return []
    found = []
    for m in re.finditer(r"\b(popen|system|runCommand)\s*\(", text):
        if re.match(r"\s*inline\b|.*\bstd::string runCommand\(const", text[text.rfind("\n", 0, m.start()) + 1:m.end()]):
            continue  # the helper's own definition
        end = matching(text, m.end() - 1, "(", ")")
        args = text[m.end():end - 1]
        # The first argument: up to a comma outside parentheses.
        depth, cut = 0, len(args)
        for j, c in enumerate(args):
            depth += c == "("
            depth -= c == ")"
            if c == "," and depth == 0:
                cut = j
                break
        program = cxx_first_program(args[:cut], text)
        if program:
            found.append((text.count("\n", 0, m.start()) + 1, program, "run"))
    if re.search(r"\bexec[lv]p?e?\s*\(", text):
        # argv lists: a braced list of strings whose first element is a literal.
        for m in re.finditer(r'std::vector<std::string>\s*\{\s*"([^"]+)"', text):
            found.append((text.count("\n", 0, m.start()) + 1, m.group(1), "run"))
    return found


# ---------------------------------------------------------------------------------------
# Launch and test files: the nodes of other packages, and the tool that runs the file.

def cmake_commands(path):
    """Programs a CMakeLists.txt runs at configure or build time: COMMAND words of
    execute_process/add_custom_command/add_custom_target and find_program names
    (CMake's own ${CMAKE_COMMAND} and other variables are skipped)."""
    text = re.sub(r"#[^\n]*", "", open(path, encoding="utf-8").read())
    found = []
    for m in re.finditer(r"\bCOMMAND\s+([^\s)]+)", text):
        if not m.group(1).startswith(("$", '"$')):
            found.append((text.count("\n", 0, m.start()) + 1, m.group(1).strip('"'), "run"))
    for m in re.finditer(r"\bfind_program\s*\(\s*\w+\s+(?:NAMES\s+)?([^\s)]+)", text, re.I):
        found.append((text.count("\n", 0, m.start()) + 1, m.group(1).strip('"'), "run"))
    return found


def launch_commands(path):
    found = [(1, "rostest" if path.endswith(".test") else "roslaunch", "run")]
    text = open(path, encoding="utf-8").read()
    for el in ET.fromstring(text).iter():
        if el.tag in ("node", "test") and el.get("pkg") and el.get("pkg") != "cemrl_ros":
            line = 1
            m = re.search(r'type="%s"' % re.escape(el.get("type", "")), text)
            if m:
                line = text.count("\n", 0, m.start()) + 1
            found.append((line, "ros:%s/%s" % (el.get("pkg"), el.get("type")), "run"))
        if el.get("launch-prefix"):
            found.append((1, el.get("launch-prefix").split()[0], "run"))
    return found


def ros_executable(name):
    """Path of a ROS node `pkg/type` as roslaunch finds it on Debian (catkin's libexec
    and share folders of the package)."""
    pkg, typ = name[4:].split("/", 1)
    for root in ("/usr/lib/" + pkg, "/usr/share/" + pkg):
        for dirpath, _, files in os.walk(root):
            if typ in files:
                return os.path.join(dirpath, typ)
    return None


# ---------------------------------------------------------------------------------------
# Python: the modules a script imports (anywhere in it), minus the scripts' own.

def imports_of(tree):
    """[(line, top-level module)] of every import statement in the tree."""
    found = []
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        found += [(node.lineno, n.split(".")[0]) for n in names
                  if n.split(".")[0] != "__future__"]
    return found


def python_uses(path):
    """[(line, name, kind)]: the modules a script imports (anywhere in it, not the
    scripts' own siblings), and the programs it starts through subprocess/os with a
    literal argv[0]."""
    tree = ast.parse(open(path, encoding="utf-8").read(), path)
    here = os.path.dirname(path)
    found = [(ln, m, "module") for ln, m in imports_of(tree)
             if not os.path.exists(os.path.join(here, m + ".py"))]
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and node.args):
            continue
        f = node.func
        name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
        if name not in ("run", "Popen", "call", "check_call", "check_output", "execvp",
                        "execv", "spawnvp"):
            continue
        argv = node.args[1] if name.startswith(("exec", "spawn")) and len(node.args) > 1 \
            else node.args[0]
        if isinstance(argv, (ast.List, ast.Tuple)) and argv.elts and \
                isinstance(argv.elts[0], ast.Constant) and isinstance(argv.elts[0].value, str):
            found.append((node.lineno, argv.elts[0].value, "run"))
    return found


def module_files(modules):
    """{module: file or None} through /usr/bin/python3's finders (nothing is imported);
    built-in and frozen modules map to the interpreter itself."""
    code = ("import importlib.util, os, sys\n"
            "for m in sys.argv[1:]:\n"
            "    try:\n"
            "        s = importlib.util.find_spec(m)\n"
            "    except Exception:\n"
            "        s = None\n"
            "    o = None if s is None else s.origin\n"
            "    if o in ('built-in', 'frozen') or (s is not None and o is None and\n"
            "                                        m in sys.builtin_module_names):\n"
            "        o = os.path.realpath(sys.executable)\n"
            "    elif o is None and s is not None and s.submodule_search_locations:\n"
            "        o = list(s.submodule_search_locations)[0]\n"
            "    print(m, o or '-')\n")
    out = subprocess.run(["/usr/bin/python3", "-c", code] + sorted(modules),
                         capture_output=True, text=True, check=True).stdout
    files = {}
    for row in out.splitlines():
        m, f = row.split(" ", 1)
        files[m] = None if f == "-" else f
    return files


# ---------------------------------------------------------------------------------------
# Debian: owners, the installed packages' dependencies, the base and the closure.

def aliases(path):
    """The path and its twin across the /usr merge (dpkg lists /bin/bash, not
    /usr/bin/bash), then the same for the symlink's target."""
    out = []
    for p in (path, os.path.realpath(path)):
        out.append(p)
        for a, b in (("/usr/bin/", "/bin/"), ("/usr/sbin/", "/sbin/"), ("/usr/lib/", "/lib/")):
            if p.startswith(a):
                out.append(b + p[len(a):])
            elif p.startswith(b):
                out.append(a + p[len(b):])
    return list(dict.fromkeys(out))


def owners(paths):
    """{path: [packages]} from one dpkg-query -S call."""
    if not paths:
        return {}
    res = subprocess.run(["dpkg-query", "-S"] + sorted(set(paths)), capture_output=True,
                         text=True)
    own = {}
    for row in res.stdout.splitlines():
        if row.startswith("diversion "):
            continue
        pkgs, _, p = row.partition(": ")
        own[p] = [x.strip().split(":")[0] for x in pkgs.split(",")]
    return own


def installed_packages():
    fmt = "${Package}\t${db:Status-Abbrev}\t${Priority}\t${Essential}\t${Pre-Depends}\t${Depends}\t${Provides}\n"
    out = subprocess.run(["dpkg-query", "-W", "-f=" + fmt], capture_output=True, text=True,
                         check=True).stdout
    pkgs, providers = {}, {}
    for row in out.splitlines():
        name, status, prio, essential, pre, dep, prov = row.split("\t")
        if not status.startswith("ii"):
            continue
        groups = [g.strip() for g in (pre + "," + dep).split(",") if g.strip()]
        pkgs[name] = {"priority": prio, "essential": essential == "yes",
                      "deps": [[re.split(r"[ (\[:]", a.strip())[0] for a in g.split("|")]
                               for g in groups]}
        for p in prov.split(","):
            if p.strip():
                providers.setdefault(re.split(r"[ (]", p.strip())[0], []).append(name)
    return pkgs, providers


def closure(start, pkgs, providers, have=frozenset()):
    """start and everything it Depends/Pre-Depends on, recursively, as installed here.
    An alternative (a | b) or a virtual package counts as the one already present
    (in `have` or found so far), else as the first installed one, as apt picks it."""
    seen, todo = set(), list(start)
    while todo:
        p = todo.pop()
        if p in seen or p not in pkgs:
            continue
        seen.add(p)
        for group in pkgs[p]["deps"]:
            cands = []
            for alt in group:
                cands += [alt] if alt in pkgs else []
                cands += providers.get(alt, [])
            if not cands or any(c in seen or c in have for c in cands):
                continue
            todo.append(cands[0])
    return seen


def read_list(path):
    names = []
    for row in open(path, encoding="utf-8"):
        row = row.split("#", 1)[0].strip()
        names += row.split()
    return names


SELF_TEST_SCRIPT = r"""#!/bin/bash
cxx=${CXX_FUZZ:-clangpp_default}
lock=(flockish "$LOCK")
f() { one; }
x=$(sub_a | sub_b "$(sub_c)")
case "$1" in
  pattern_word|-h) in_case ;;
  *) sed -n '2,3p' ;;
esac
cat <<'END'
heredoc_word arg
END
"$cxx" -v && "${lock[@]}" after_lock; f
timeout -s INT 5 wrapped_by_timeout --x
mapfile -t m < <(procsub -H dir)
command -v probe_a >/dev/null || command -v probe_b
for w in loop_word; do in_loop "$w"; done
echo "quoted_word $(in_quotes)" >out_file 2>&1
"""
SELF_TEST_EXPECTED = {("clangpp_default", "run"), ("flockish", "run"), ("after_lock", "run"),
                      ("one", "run"), ("sub_a", "run"), ("sub_b", "run"), ("sub_c", "run"),
                      ("in_case", "run"), ("sed", "run"), ("cat", "run"),
                      ("timeout", "run"), ("wrapped_by_timeout", "run"), ("procsub", "run"),
                      ("probe_a", "probe"), ("probe_b", "probe"), ("in_loop", "run"),
                      ("in_quotes", "run")}


def self_test():
    """The shell parser on the constructs our scripts use: what it must find and what it
    must not take for a command (case patterns, heredocs, loop words, options, a
    function's name), and the C++ reader on the three shapes of our tests' calls."""
    import tempfile
    with tempfile.NamedTemporaryFile("w", suffix=".sh", delete=False) as f:
        f.write(SELF_TEST_SCRIPT)
    try:
        got = {(name, kind) for _, name, kind in shell_commands(f.name)}
    finally:
        os.unlink(f.name)
    if got != SELF_TEST_EXPECTED:
        print("check_packages: self-test of the shell parser failed: missed %s, extra %s" %
              (sorted(SELF_TEST_EXPECTED - got), sorted(got - SELF_TEST_EXPECTED)))
        return False
    cxx = cxx_first_program('"FOO=1 " + dir + "/x"', "") is None and \
        cxx_first_program('"rosnode kill " + node', "") == "rosnode" and \
        cxx_first_program("command.c_str()", 'const std::string command = "prog a";') == "prog"
    if not cxx:
        print("check_packages: self-test of the C++ command reader failed")
        return False
    return True


def main():
    if not self_test():
        return 2
    args = [a for a in sys.argv[1:] if not a.startswith("-")]
    verbose = "--verbose" in sys.argv or "-v" in sys.argv
    repo = os.path.abspath(args[0] if args else os.path.join(os.path.dirname(__file__), ".."))
    os.chdir(repo)

    pkgs, providers = installed_packages()
    # debootstrap --variant=minbase: the Essential and Priority: required packages and apt
    # (/usr/share/debootstrap/scripts/debian-common, `base="apt"` for minbase).
    base_roots = [p for p, v in pkgs.items() if v["essential"] or v["priority"] == "required"]
    base = closure(base_roots + ["apt"], pkgs, providers)

    lists = {"main": ["scripts/debian_packages.txt"],
             "bench": ["scripts/debian_packages.txt", "scripts/bench_packages.txt"]}
    allowed = {}
    problems = []
    # The benchmark's extra packages (PyTorch) are for a benchmark run only, not CI: its
    # sources are checked where they are installed.
    bench_only = [n for n in read_list(lists["bench"][-1]) if n not in pkgs]
    bench_installed = not bench_only
    if not bench_installed:
        print("check_packages: bench/*.sh and bench/*.py not checked: %s (from %s) not "
              "installed here" % (" ".join(bench_only), lists["bench"][-1]))
        del lists["bench"]
    for key, files in lists.items():
        named = [n for f in files for n in read_list(f)]
        for n in named:
            if n not in pkgs:
                problems.append("%s names %s, which is not installed here: install the list "
                                "first (scripts/cemrl.sh build), or fix the name" % (files[-1], n))
        allowed[key] = closure(named, pkgs, providers, base) | base

    # What each source calls: (file, line, name, kind, list key).
    uses = []
    for f in sorted(glob.glob("scripts/*.sh") + [".ci/run"] + glob.glob("bench/*.sh")):
        key = "bench" if f.startswith("bench/") else "main"
        uses += [(f, ln, name, kind, key) for ln, name, kind in shell_commands(f)]
    for f in sorted(glob.glob("launch/*.launch") + glob.glob("bench/*.launch") +
                    glob.glob("test/ros/*.test")):
        uses += [(f, ln, name, kind, "main") for ln, name, kind in launch_commands(f)]
    uses += [("CMakeLists.txt", ln, name, kind, "main")
             for ln, name, kind in cmake_commands("CMakeLists.txt")]
    for f in sorted(glob.glob("test/**/*.cpp", recursive=True) +
                    glob.glob("test/**/*.h", recursive=True)):
        uses += [(f, ln, name, kind, "main") for ln, name, kind in cxx_commands(f)]
    for f in sorted(glob.glob("scripts/*.py") + glob.glob("bench/*.py")):
        key = "bench" if f.startswith("bench/") else "main"
        uses += [(f, ln, name, kind, key) for ln, name, kind in python_uses(f)]
    if not bench_installed:
        uses = [u for u in uses if u[4] != "bench"]
    modules = [(f, ln, m, key) for f, ln, m, kind, key in uses if kind == "module"]
    # A script that installs a tool itself (minimal_root.sh: debootstrap, on the host that
    # makes the root) may use it: those packages count for that script.
    self_installed = {}
    for f, ln, name, kind, key in uses:
        if kind == "installs":
            self_installed.setdefault(f, set()).add(name)
    uses = [u for u in uses if u[3] not in ("module", "installs")]
    for f in self_installed:
        self_installed[f] |= closure(self_installed[f], pkgs, providers, base)

    # Resolve every name to a path on this machine.
    resolved = {}  # (name) -> path or None
    for f, ln, name, kind, key in uses:
        if name in resolved:
            continue
        if name.startswith("ros:"):
            resolved[name] = ros_executable(name)
        elif "/" in name:
            # Absolute: a system program; relative: one of this repository's own files.
            resolved[name] = name if name.startswith("/") and os.path.exists(name) else \
                ("repo" if not name.startswith("/") else None)
        else:
            resolved[name] = shutil.which(name, path=SEARCH_PATH)
    mod_files = module_files({m for _, _, m, _ in modules})
    paths = [a for p in list(resolved.values()) + list(mod_files.values())
             if p and p != "repo" for a in aliases(p)]
    own = owners(paths)

    def owner_of(path):
        for a in aliases(path):
            if a in own:
                return own[a]
        return []

    checked = 0
    probes = {}  # (file, line) -> [(name, ok, why)] : one of them must pass
    for f, ln, name, kind, key in uses:
        where = "%s:%d" % (f, ln)
        label = name[4:] + " (ROS node)" if name.startswith("ros:") else name
        path = resolved[name]
        if path == "repo":
            continue
        checked += 1
        own_install = self_installed.get(f, set())
        if path is None and name in own_install:
            continue  # the script installs the package of that name before it runs it
        if path is None:
            why = ("%s: %s is not installed on this machine, so no package of the list "
                   "provides it: add the Debian package that does to %s" %
                   (where, label, lists[key][-1]))
            ok = False
        else:
            pk = owner_of(path)
            ok = any(p in allowed[key] or p in own_install for p in pk)
            if not pk:
                why = ("%s: %s (%s) belongs to no Debian package (installed by hand?): "
                       "use a packaged program" % (where, label, path))
            else:
                why = ("%s: %s (%s) belongs to %s, which %s neither names nor pulls in "
                       "(Depends/Pre-Depends), and which a minbase root lacks: add %s to "
                       "the list" % (where, label, path, " or ".join(pk), lists[key][-1],
                                     pk[0]))
            if verbose:
                print("%s: %s -> %s -> %s%s" % (where, label, path, ", ".join(pk) or "-",
                                                "" if ok else "  MISSING"))
        if kind == "probe":
            probes.setdefault((f, ln), []).append((ok, why))
        elif not ok:
            problems.append(why)
    for (f, ln), alts in probes.items():
        if not any(ok for ok, _ in alts):  # `command -v a || command -v b`: one suffices
            problems.append(alts[0][1])
    for f, ln, m, key in modules:
        where = "%s:%d" % (f, ln)
        checked += 1
        path = mod_files.get(m)
        if path is None:
            problems.append("%s: Python module %s is not importable by /usr/bin/python3 "
                            "here: add the Debian package that provides it (python3-...) "
                            "to %s" % (where, m, lists[key][-1]))
            continue
        pk = owner_of(path)
        ok = any(p in allowed[key] for p in pk)
        if verbose:
            print("%s: import %s -> %s -> %s%s" % (where, m, path, ", ".join(pk) or "-",
                                                   "" if ok else "  MISSING"))
        if not pk:
            problems.append("%s: Python module %s (%s) belongs to no Debian package "
                            "(pip?): use the Debian package" % (where, m, path))
        elif not ok:
            problems.append("%s: Python module %s (%s) belongs to %s, which %s neither names "
                            "nor pulls in: add %s to the list" %
                            (where, m, path, " or ".join(pk), lists[key][-1], pk[0]))
    for p in dict.fromkeys(problems):
        print("check_packages: " + p)
    if problems:
        print("check_packages: FAILED: %d problems (%d commands and modules checked)" %
              (len(set(problems)), checked))
        return 1
    print("check_packages: %d commands and modules of the scripts, launch files and tests "
          "are installed by the list (or a minbase root)" % checked)
    return 0


if __name__ == "__main__":
    sys.exit(main())
