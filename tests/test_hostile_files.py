"""Hostile input files and safe outputs (issue 13): special files, size cap, YAML alias bombs,
duplicate keys, echoed input cut short, and atomic, no-clobber, no-symlink output writes."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest

from quasigrasp import atomic
from quasigrasp.cli import main
from quasigrasp.files import json_input
from quasigrasp.files.grasp_file import load_grasp
from quasigrasp.validation import GraspInputError

GOOD = {"dimension": 2,
        "contacts": [{"point": [0, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]},
                     {"point": [0, 0.5], "normal": [1, 0]}],
        "external_wrench": [-0.5, -1, -0.5]}


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def good_file(tmp_path: Path) -> str:
    p = tmp_path / "g.json"
    p.write_text(json.dumps(GOOD))
    return str(p)


def test_fifo_input_refused_without_blocking(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fifo = tmp_path / "in.json"
    os.mkfifo(fifo)
    start = time.monotonic()
    code, out, err = run(["analyze", str(fifo)], capsys)
    assert time.monotonic() - start < 1.0
    assert (code, out) == (2, "")
    assert err == f"quasigrasp: error: file: {fifo}: not a regular file (a FIFO)\n"


def test_fifo_gif_target_refused_without_blocking(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fifo = tmp_path / "out.gif"
    os.mkfifo(fifo)
    start = time.monotonic()
    code, out, err = run(["simulate", str(tmp_path / "no_scene.json"), "--gif", str(fifo)], capsys)
    assert time.monotonic() - start < 1.0
    assert (code, out) == (2, "")
    assert err == f"quasigrasp: error: --gif: {fifo}: exists (use --force to overwrite)\n"


def test_dev_zero_refused_unread(capsys: pytest.CaptureFixture[str]) -> None:
    start = time.monotonic()
    code, _out, err = run(["analyze", "/dev/zero"], capsys)
    assert time.monotonic() - start < 1.0
    assert (code, err) == (2, "quasigrasp: error: file: /dev/zero: not a regular file (a character device)\n")


def test_directory_refused(tmp_path: Path) -> None:
    with pytest.raises(GraspInputError) as info:
        load_grasp(tmp_path)
    assert (info.value.field, info.value.problem) == ("file", f"{tmp_path}: not a regular file (a directory)")


def test_batch_directory_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    d = tmp_path / "records"
    d.mkdir()
    code, _, err = run(["batch", str(d)], capsys)
    assert code == 2 and "a directory" in err and err.startswith("quasigrasp: error: ")


def test_size_cap(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(json_input, "MAX_INPUT_BYTES", 10)
    path = good_file(tmp_path)
    size = os.path.getsize(path)
    code, _, err = run(["analyze", path], capsys)
    assert (code, err) == (2, f"quasigrasp: error: file: {path}: too large ({size} bytes; at most 10 are read)\n")


BOMB = 'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n' + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [" + ",".join([f"*{chr(97 + i)}"] * 9) + "]\n" for i in range(8))


def test_yaml_alias_bomb_refused_fast(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert len(BOMB.encode()) <= 600
    p = tmp_path / "bomb.yaml"
    p.write_text(BOMB)
    start = time.monotonic()
    code, out, err = run(["analyze", str(p)], capsys)
    assert time.monotonic() - start < 1.0
    assert (code, out) == (2, "")
    assert err == (f"quasigrasp: error: file: {p}: YAML aliases expand to more than 100000 extra nodes "
                   "(490329064 in all, 28 written)\n")


def test_yaml_duplicate_key_named(tmp_path: Path) -> None:
    p = tmp_path / "g.yaml"
    p.write_text("dimension: 2\ncontacts: []\ndimension: 3\n")
    with pytest.raises(GraspInputError) as info:
        load_grasp(p)
    assert str(info.value) == f"file: {p}: duplicate key 'dimension' (line 3)"


def test_json_duplicate_key_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "g.json"
    p.write_text(json.dumps(GOOD)[:-1] + ', "external_wrench": [0, -1, 0]}')
    code, _, err = run(["analyze", str(p)], capsys)
    assert (code, err) == (2, f"quasigrasp: error: file: {p}: duplicate key 'external_wrench'\n")


def test_duplicate_key_in_scene_and_batch(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = tmp_path / "s.json"
    scene.write_text('{"steps": 1, "steps": 2}')
    code, _, err = run(["simulate", str(scene)], capsys)
    assert (code, err) == (2, f"quasigrasp: error: file: {scene}: duplicate key 'steps'\n")
    records = tmp_path / "b.jsonl"
    records.write_text(json.dumps(GOOD) + "\n" + '{"dimension": 2, "dimension": 2}\n')
    code, out, _ = run(["batch", str(records)], capsys)
    results = [json.loads(line) for line in out.splitlines()]
    assert code == 2 and results[0]["ok"] is True and results[1]["ok"] is False
    assert "line: 2: duplicate key 'dimension'" in json.dumps(results[1]["error"])


def test_long_unknown_key_cut(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "g.json"
    p.write_text(json.dumps({**GOOD, "k" * 10_000_000: 1}))
    code, _, err = run(["analyze", str(p)], capsys)
    assert code == 2
    line = err.rstrip("\n")
    assert line.startswith("quasigrasp: error: " + "k" * 100)
    field = line[len("quasigrasp: error: "):].split(": ")[0]
    assert len(field) <= 200 and field.endswith("... (cut)")
    assert len(line) < 600


@pytest.mark.parametrize(("key", "field"), [("", "''"), ("a\nb", "'a\\nb'"), (" ", "' '"), ("\t", "'\\t'")])
def test_empty_or_multiline_key_named_on_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str], key: str,
                                                  field: str) -> None:
    """A top-level or nested key that is empty, blank or holds a newline is quoted: the field name is
    never empty and the message stays one line."""
    p = tmp_path / "g.json"
    p.write_text(json.dumps({**GOOD, key: 1}))
    code, out, err = run(["analyze", str(p)], capsys)
    assert (code, out) == (2, "")
    assert err.count("\n") == 1
    assert err.startswith(f"quasigrasp: error: {field}: unknown key (allowed: ")
    nested = {**GOOD, "contacts": [{**GOOD["contacts"][0], key: 1}, *GOOD["contacts"][1:]]}
    with pytest.raises(GraspInputError) as info:
        load_grasp(_write(tmp_path / "n.json", nested))
    assert info.value.field == f"contacts[0].{field}"


def _write(path: Path, obj: object) -> str:
    path.write_text(json.dumps(obj))
    return str(path)


def test_plot_existing_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    out = tmp_path / "existing.png"
    out.write_bytes(b"old")
    code, _, err = run(["plot", good_file(tmp_path), "-o", str(out)], capsys)
    assert (code, err) == (2, f"quasigrasp: error: -o: {out}: exists (use --force to overwrite)\n")
    assert out.read_bytes() == b"old"
    code, stdout, err = run(["plot", good_file(tmp_path), "-o", str(out), "--force"], capsys)
    assert code == 0, err
    assert stdout.startswith(f"wrote {out}: ")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["existing.png", "g.json"]


def test_symlink_target_not_written_through(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    link = tmp_path / "link.png"
    link.symlink_to(victim)
    code, _, err = run(["plot", good_file(tmp_path), "-o", str(link)], capsys)
    assert (code, err) == (2, f"quasigrasp: error: -o: {link}: is a symbolic link "
                              "(use --force to replace the link itself)\n")
    assert victim.read_text() == "precious" and link.is_symlink()
    code, _, err = run(["plot", good_file(tmp_path), "-o", str(link), "--force"], capsys)
    assert code == 0, err
    assert victim.read_text() == "precious"
    assert not link.is_symlink() and link.read_bytes()[:4] == b"\x89PNG"


def test_dangling_symlink_refused(tmp_path: Path) -> None:
    link = tmp_path / "out.json"
    link.symlink_to(tmp_path / "nowhere.json")
    with pytest.raises(GraspInputError) as info:
        atomic.write_atomic(link, "{}", field="--json")
    assert str(info.value) == f"--json: {link}: is a symbolic link (use --force to replace the link itself)"
    assert not (tmp_path / "nowhere.json").exists()


def test_interrupted_write_keeps_old_file(tmp_path: Path) -> None:
    target = tmp_path / "out.png"
    target.write_bytes(b"old")

    def writer(tmp: str) -> None:
        Path(tmp).write_bytes(b"half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic.write_atomic(target, writer, force=True)
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.png"]


def test_interrupted_replace_keeps_old_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "g.json"
    target.write_text("old")

    def fail(src: object, dst: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "replace", fail)
    with pytest.raises(GraspInputError) as info:
        atomic.write_atomic(target, "new", force=True, field="-o")
    assert str(info.value) == f"-o: {target} cannot be written (No space left on device)"
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.json"]


def test_save_grasp_no_clobber(tmp_path: Path) -> None:
    import quasigrasp as qg

    g = qg.Grasp.planar([[0, 0]], [[0, 1]], external_wrench=[0, -1, 0])
    p = tmp_path / "g.json"
    qg.save_grasp(g, p)
    with pytest.raises(GraspInputError) as info:
        qg.save_grasp(g, p)
    assert str(info.value) == f"path: {p}: exists (use --force to overwrite)"
    qg.save_grasp(g, p, force=True)
    assert load_grasp(p).n_c == 1
