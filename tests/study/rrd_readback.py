"""Reading ``.rrd`` recordings back in the tests (rerun 0.41's ``RrdReader``)."""

import numpy as np
from rerun.chunk import RrdReader

from quatspline.study.recordings.fit_case import TIMELINE


def entity_batches(path):
    """Entity path -> the record batches of its data chunks."""
    out = {}
    for chunk in RrdReader(path).stream().to_chunks():
        out.setdefault(str(chunk.entity_path), []).append(chunk.to_record_batch())
    return out


def blueprint_fields(path):
    """Blueprint entity path -> {component name: first row value} of its chunks."""
    reader = RrdReader(path)
    (store,) = reader.blueprints()
    out = {}
    for chunk in reader.stream(store=store).to_chunks():
        row = chunk.to_record_batch().to_pylist()[0]
        out.setdefault(str(chunk.entity_path), {}).update(
            {k.split(":")[-1]: v for k, v in row.items()}
        )
    return out


def column(batches, suffix):
    """Values of the component column ending in ``suffix``, over the batches that hold it."""
    vals = []
    for b in batches:
        names = [n for n in b.schema.names if n.endswith(suffix)]
        if names:
            vals += b.column(names[0]).to_pylist()
    return vals


def timed(batches, suffix):
    """(travel_um, rows) of a component logged on the timeline, sorted by time."""
    times, vals = [], []
    for b in batches:
        names = [n for n in b.schema.names if n.endswith(suffix)]
        if names and TIMELINE in b.schema.names:
            times.append(b.column(TIMELINE).to_numpy())
            vals += b.column(names[0]).to_pylist()
    t = np.concatenate(times)
    order = np.argsort(t, kind="stable")
    return t[order], [vals[k] for k in order]
