"""The last lines of every validation figure: grid, legend, layout, file, close."""

from __future__ import annotations

from pathlib import Path


def finish_figure(figure, axes, path: str | Path, dpi: int = 120, legend_size: int = 8) -> None:
    """Grid and legend on each of ``axes`` (one axis or a sequence), tight layout, save to
    ``path`` (PNG) and close the figure."""
    import matplotlib.pyplot as plt

    for axis in (axes if isinstance(axes, (list, tuple)) else [axes]):
        axis.grid(True, alpha=0.3)
        if axis.get_legend_handles_labels()[0]:        # a legend only where a line is labelled
            axis.legend(fontsize=legend_size)
    figure.tight_layout()
    figure.savefig(path, dpi=dpi)
    plt.close(figure)
