"""The evaluation report: eval.json, and eval.md's table of the paper's rows (`tress eval`)."""
from __future__ import annotations

import json
from pathlib import Path

from tress.atomic import write_text
from tress.learn.evaluate import CURLY_SHARE, CURLY_STYLES


TABLE_ROWS = (  # (section, key, label); a section "a.b" is report["a"]["b"]
    ("reconstruction", "guide_to_input_guides", "Table 2: guide CD to input guides (x1e-4)"),
    ("reconstruction", "guide_to_dense_hair", "Table 2: guide CD to GT dense hair (x1e-4)"),
    ("reconstruction", "dense_learned", "Table 3: densified CD to GT dense, learned (x1e-4)"),
    ("reconstruction", "dense_nearest_guide", "Table 3: ... nearest reconstructed guide copy"),
    ("reconstruction", "dense_nearest_true_guide", "Table 3: ... nearest true guide copy"),
    ("reconstruction", "dense_from_true_guides", "Densified from the true guides (tress densify)"),
    ("reconstruction", "curl_mae", "Table 5: curl coefficient MAE (x100 units)"),
    ("reconstruction", "curl_mae_zero", "Table 5: ... predicting zero"),
    ("reconstruction", "curl_amplitude_ratio", "Curl amplitude, reconstructed / true"),
    ("reconstruction", "curl_amplitude_pooled", "... over all test strands together"),
    *(("reconstruction", f"{key}_{style}", f"Table 5, {style}: {label}") for style in CURLY_STYLES
      for key, label in (("curl_mae", "curl MAE"), ("curl_mae_zero", "predicting zero"),
                         ("curl_amplitude_ratio", "amplitude ratio"))),
    ("generation", "mmd", "Generation: MMD-CD (x1e-4)"),
    ("generation", "cov", "Generation: COV"),
    ("generation", "one_nna", "Generation: 1-NNA (0.5 ideal)"),
    ("generation", "inside_head", "Generation: points inside the head"),
    ("generation", "inside_head_1mm", "Generation: points > 1 mm inside"),
    ("generation", "inside_head_raw", "Generation: ... before keep-out"),
    ("generation", "roots_off_scalp", "Generation: roots off the scalp"),
    ("generation", "clump_similarity", "Generation: curl similarity of nearest-root neighbours"),
    ("generation", "clump_similarity_data", "... in the test hairstyles"),
    ("generation", "curly_share", f"Generation: share of curly samples (curl band > {CURLY_SHARE})"),
    ("generation", "curly_share_data", "... of curly test hairstyles"),
    ("styles", "recognised_min", "Styles: least share of a style's samples recognised as it"),
    ("styles", "any_styles_reached", "Styles: styles among 44 draws of any"),
    ("generation", "face_crossing", "Generation, N(0, I): strands in front of the face"),
    ("styles", "face_crossing", "Styles, any: strands in front of the face"),
    ("styles", "face_crossing_data", "... in the training hairstyles"),
    ("styles.any", "mmd", "Styles, any: MMD-CD (x1e-4)"),
    ("styles.any", "cov", "Styles, any: COV"),
    ("styles.any", "one_nna", "Styles, any: 1-NNA (0.5 ideal)"),
    ("generation_data", "mmd", "Training hairstyles as samples: MMD-CD (x1e-4)"),
    ("generation_data", "cov", "Training hairstyles as samples: COV"),
    ("generation_data", "one_nna", "Training hairstyles as samples: 1-NNA"),
)


def lookup(report: dict, section: str, key: str):
    """report[a][b][key] for a section "a.b"; None where a part is missing."""
    node = report
    for part in (*section.split("."), key):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def markdown(reports: dict[str, dict]) -> str:
    """One column per evaluated model."""
    names = list(reports)
    lines = ["| metric | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for section, key, label in TABLE_ROWS:
        cells = []
        for name in names:
            value = lookup(reports[name], section, key)
            value = value["mean"] if isinstance(value, dict) else value
            cells.append("" if value is None else f"{value:.4g}")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_reports(reports: dict[str, dict], out: Path) -> tuple[Path, Path]:
    """eval.json and eval.md in `out`, each written whole (temp file, then rename)."""
    out.mkdir(parents=True, exist_ok=True)
    paths = out / "eval.json", out / "eval.md"
    for path, text in zip(paths, (json.dumps(reports, indent=2), markdown(reports))):
        write_text(path, text)
    return paths
