#!/usr/bin/env bash
# Checks that a default (CEMRL_NATIVE=OFF) build runs on any x86-64 CPU: no instruction
# beyond baseline x86-64 (SSE2) anywhere in the shipped binaries except in the functions
# that are reached only after a run-time CPU check, the dispatched kernels. Their naming
# convention: the demangled name says "avx2" or "avx512" (any case; sgemm_avx2.cpp,
# sgemm_avx512.cpp), or it is one of gemm_bf16.cpp's AVX512-BF16 hardware functions
# (CEMRL_BF16_TARGET; listed below by name, as that file names them).
#
#   scripts/check_isa.sh [WS]   WS: the catkin workspace (default $CEMRL_WS, else .ws/)
#
# 1. objdump -d of devel/lib/libcemrl_*.so and every executable in devel/lib/cemrl_ros/
#    except the tests (test binaries are never shipped, and one is built for AVX2 on
#    purpose): fails on any ymm / zmm / mask register, xmm16-31, VEX / EVEX instruction
#    (AVX, AVX2, FMA, F16C, AVX-512 all start with v), AVX-512 mask instruction, or
#    BMI1/2, LZCNT, POPCNT, MOVBE, ADX, SSE3, SSSE3, SSE4.1/4.2, AES, PCLMUL, SHA, in a
#    function outside the convention. tzcnt is not counted: GCC's baseline code uses
#    `rep bsf`, which disassembles as tzcnt and runs as bsf on older CPUs.
# 2. The kernels' object files define, as global or weak symbols, only names of the
#    convention: an inline function or template instantiated there would be compiled
#    with the kernel's flags, and the linker may keep that copy for the whole program
#    (a baseline caller then runs AVX-512 code) even where the final link happens to
#    keep a baseline one, so step 1 alone could miss it.
# 3. Positive control: the AVX-512 kernel's function does carry zmm instructions in
#    libcemrl_core.so, so that a scan that reads nothing cannot pass.
set -euo pipefail
export PATH=/usr/bin:$PATH
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${1:-${CEMRL_WS:-$repo/.ws}}
lib=$ws/devel/lib
[[ -f $lib/libcemrl_core.so ]] || { echo "check_isa: no $lib/libcemrl_core.so (build first)" >&2; exit 2; }

binaries=("$lib"/libcemrl_*.so)
for f in "$lib"/cemrl_ros/*; do
  [[ -f $f && -x $f && $(basename "$f") != *test* ]] && binaries+=("$f")
done
objects=()
while IFS= read -r o; do objects+=("$o"); done < <(find "$ws/build" -name 'sgemm_avx*.cpp.o' 2>/dev/null | sort)
if [[ ${#objects[@]} -lt 2 ]]; then
  echo "check_isa: the kernels' objects (sgemm_avx2.cpp.o, sgemm_avx512.cpp.o) not found under $ws/build" >&2
  exit 2
fi

python3 - "${#binaries[@]}" "${binaries[@]}" "${objects[@]}" <<'EOF'
import re, subprocess, sys

n = int(sys.argv[1])
binaries, objects = sys.argv[2:2 + n], sys.argv[2 + n:]

allowed = re.compile(
    r"avx2|avx512"
    # gemm_bf16.cpp's hardware kernel (CEMRL_BF16_TARGET), called after haveBf16Hardware().
    r"|\bcemrl::nn::\(anonymous namespace\)::(hardwareProduct|packLanes<|packDepth<|"
    r"convertRun|laneMask|micro<)", re.I)
registers = re.compile(r"%(ymm|zmm)\d+|%k[0-7]\b|%xmm(1[6-9]|2\d|3[01])\b")
mnemonics = re.compile(
    r"(?:^|\s)(?:"
    r"v(?!err\b|erw\b)[a-z0-9]+"                                   # VEX / EVEX
    r"|k(?:and|andn|or|xor|xnor|not|mov|shiftl|shiftr|test|ortest|add|unpck)[bwdq]{1,2}"
    r"|andn|bextr|blsi|blsmsk|blsr|bzhi|mulx|pdep|pext|rorx|sarx|shlx|shrx"  # BMI1/2
    r"|lzcnt|popcnt|movbe|adcx|adox|crc32"
    r"|addsubp[sd]|haddp[sd]|hsubp[sd]|lddqu|movddup|movs[hl]dup|fisttp[sl]?"  # SSE3
    r"|pabs[bwd]|palignr|ph(?:add|sub)(?:w|d|sw)|pmaddubsw|pmulhrsw|pshufb|psign[bwd]"  # SSSE3
    r"|blendv?p[sd]|pblendvb|pblendw|dpp[sd]|extractps|insertps|movntdqa|mpsadbw"  # SSE4.1
    r"|packusdw|pcmpeqq|pextr[bdq]|pinsr[bdq]|phminposuw|pmaxs[bd]|pmaxu[wd]|pmins[bd]"
    r"|pminu[wd]|pmov[sz]x[bwd][wdq]|pmuldq|pmulld|ptest|round[ps][sd]"
    r"|pcmp[ei]str[im]|pcmpgtq"                                      # SSE4.2
    r"|aes[a-z]*|pclmul[a-z]*|sha(?:1|256)[a-z0-9]*|rdrand|rdseed"
    r")(?:\s|$)")

def disassembly(path):
    out = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", path],
                         check=True, capture_output=True, text=True).stdout
    function = None
    for line in out.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            function = m.group(1)
            continue
        m = re.match(r"^\s+[0-9a-f]+:\s+(.*)$", line)
        if m and function is not None:
            # Drop the symbol name objdump appends in <...> (a call to `void f<...>()` or
            # foo_vmovups@plt is not a VEX instruction).
            yield function, m.group(1).split("<", 1)[0].strip()

prefixes = {"rep", "repz", "repnz", "repe", "repne", "lock", "notrack", "bnd", "data16",
            "addr32", "cs", "ds", "es", "ss", "fs", "gs"}

def beyond(insn):
    words = insn.split()
    while words and (words[0] in prefixes or words[0].startswith("rex")):
        words = words[1:]
    if not words:
        return False
    return registers.search(insn) or mnemonics.search(words[0])

failed = False
kernel_zmm = False
for path in binaries:
    bad = {}
    for function, insn in disassembly(path):
        if not beyond(insn):
            continue
        if allowed.search(function):
            if "%zmm" in insn and "avx512" in function.lower() and "libcemrl_core" in path:
                kernel_zmm = True
            continue
        bad.setdefault(function, insn)
    if bad:
        failed = True
        print(f"FAIL {path}: {len(bad)} function(s) outside the dispatched kernels use "
              "instructions beyond baseline x86-64, e.g.:")
        for function, insn in list(bad.items())[:15]:
            print(f"  {function}: {insn}")
    else:
        print(f"ok   {path}")

for path in objects:
    out = subprocess.run(["nm", "-C", "--defined-only", path], check=True,
                         capture_output=True, text=True).stdout
    bad = []
    for line in out.splitlines():
        parts = line.split(None, 2)
        # Upper case: global; u, v, w, i: unique global, weak object, weak, ifunc.
        if len(parts) == 3 and (parts[1].isupper() or parts[1] in ("u", "v", "w", "i")):
            if not allowed.search(parts[2]):
                bad.append(f"{parts[1]} {parts[2]}")
    if bad:
        failed = True
        print(f"FAIL {path}: external symbols outside the naming convention (the linker "
              "may use these ISA-specific copies for baseline callers):")
        for b in bad[:15]:
            print(f"  {b}")
    else:
        print(f"ok   {path} (external symbols all named for their kernel)")

if not kernel_zmm:
    failed = True
    print("FAIL positive control: no zmm instruction found in the AVX-512 kernel of "
          "libcemrl_core.so (is the disassembly being read?)")
print("check_isa:", "FAILED" if failed else
      f"passed ({len(binaries)} binaries, {len(objects)} kernel objects)")
sys.exit(1 if failed else 0)
EOF
