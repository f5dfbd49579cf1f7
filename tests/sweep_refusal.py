"""The sweep CLI's refusal, as the sweep tests expect it: exit 2 and one line naming each word."""

from validation.sweep import cli


def refused(capsys, argv, *words) -> str:
    """The CLI exits 2 with one line starting "error:" and naming each of ``words``; that line."""
    assert cli.cli(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("error:"), err
    for w in words:
        assert w in err, (w, err)
    return err
