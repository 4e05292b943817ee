#!/usr/bin/env python3
"""Every citation of the Sylvester-equation paper in the source tree uses the paper's own numbers.

The paper numbers theorems, lemmas, assumptions, propositions, remarks and examples with one
counter per section. This check knows which kind each number has and refuses, with file and
line, a citation whose kind does not match ("Theorem 3.2": 3.2 is an assumption), a number the
paper does not have, and a few subject pairings that an old numbering used ("Theorem 3.4 output
feedback": output feedback is Theorem 3.7).

    python3 tests/docs/paper_numbering_check.py <source dir>
"""
import os
import re
import sys

KIND = {
    "3.1": "Assumption", "3.2": "Assumption", "3.3": "Lemma", "3.4": "Theorem",
    "3.5": "Proposition", "3.6": "Assumption", "3.7": "Theorem", "3.8": "Remark",
    "3.9": "Assumption", "3.10": "Remark",
    "4.1": "Assumption", "4.2": "Assumption", "4.3": "Lemma", "4.4": "Theorem",
    "4.5": "Proposition", "4.6": "Remark", "4.7": "Assumption", "4.8": "Remark",
    "5.1": "Example", "5.2": "Example", "5.3": "Remark",
}
WRONG_SUBJECT = [
    (re.compile(r"Theorem 3\.4[^.\n]{0,12}output feedback"), "output feedback is Theorem 3.7"),
    (re.compile(r"Theorem 3\.7[^.\n]{0,12}state feedback"), "state feedback is Theorem 3.4"),
]
CITATION = re.compile(r"\b(Theorem|Lemma|Proposition|Assumption|Remark|Example)(s?) (\d\.\d+)((?: ?[/,–-] ?\d\.\d+)*)")
SKIP_DIRS = {".git", "build", "__pycache__"}
TEXT = (".h", ".cpp", ".md", ".yaml", ".py", ".txt", ".cmake", ".sh", ".in")


def check(root):
    problems = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if d not in SKIP_DIRS and not d.startswith("build")]
        for name in files:
            if not name.endswith(TEXT) or name == os.path.basename(__file__):
                continue
            path = os.path.join(folder, name)
            with open(path, encoding="utf-8", errors="replace") as handle:
                for number, line in enumerate(handle, 1):
                    for match in CITATION.finditer(line):
                        kind = match.group(1)
                        numbers = [match.group(3)] + re.findall(r"\d\.\d+", match.group(4))
                        for cited in numbers:
                            if KIND.get(cited) != kind:
                                expected = KIND.get(cited)
                                what = "no numbered statement" if expected is None else \
                                    ("an " if expected[0] in "AEIOU" else "a ") + expected
                                problems.append(f"{path}:{number}: '{kind} {cited}': in the paper {cited} is {what}")
                    for pattern, why in WRONG_SUBJECT:
                        if pattern.search(line):
                            problems.append(f"{path}:{number}: '{pattern.search(line).group(0)}': {why}")
    return problems


if __name__ == "__main__":
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    found = check(root)
    for problem in found:
        print(problem)
    print(f"paper numbering: {len(found)} wrong citation(s)")
    sys.exit(1 if found else 0)
