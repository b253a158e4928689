"""Progress bars for long runs (rich), silent when not attached to a terminal unless forced."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from typing import Any, TypeVar

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

T = TypeVar("T")


def track(items: Iterable[T], description: str, total: int | None = None,
          enabled: bool = True) -> Iterator[T]:
    """Iterate over ``items`` showing a progress bar on stderr.

    Args:
        items: the iterable to consume.
        description: what is being done, e.g. ``"friction sweep"``.
        total: the number of items when ``len(items)`` is unavailable.
        enabled: ``False`` disables the bar (``--quiet``).
    """
    if not enabled:
        yield from items
        return
    if total is None and hasattr(items, "__len__"):
        total = len(items)  # type: ignore[arg-type]
    columns = (TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn())
    # stderr: stdout carries only the command's output (the JSON of --json)
    with Progress(*columns, transient=False, console=Console(stderr=True)) as bar:
        task = bar.add_task(description, total=total)
        for item in items:
            yield item
            bar.advance(task)


def parallel_map(fn: Any, items: Sequence[Any], label: str, quiet: bool = False, workers: int = 2,
                 kind: str = "process") -> list[Any]:
    """``[fn(i) for i in items]`` on a local pool, in order, with a progress bar.

    Args:
        fn: the function (picklable for ``kind="process"``). items: its arguments.
        label: the progress bar's description. quiet: no bar.
        workers: pool size; ``<= 1`` runs in this process.
        kind: ``"process"`` (Python-bound loops, e.g. a servo controller per step) or ``"thread"``
            (MuJoCo releases the GIL in ``mj_step``; closures allowed).
    """
    from legval.experiments.common.stopping import local_pool

    if workers <= 1:
        return [fn(i) for i in track(items, label, enabled=not quiet)]
    with local_pool(workers, kind) as pool:  # a stop ends it at once
        return list(track(pool.map(fn, items), label, total=len(items), enabled=not quiet))
