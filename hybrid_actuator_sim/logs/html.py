"""
A self-contained HTML report: the summary table and zoomable time plots (Plotly).

One file, Plotly's JavaScript embedded, so it opens offline from disk. The time plots share
their time axis: shaft position, the cycle-averaged and the raw velocity, the pressures
and the reed openings at the state rate, with every command change drawn as a labelled
vertical line. The high-rate trace is added in each segment's representative window (a
few pumping cycles), so zooming in there shows the cycle itself. Samples go in as float32
(plenty for plotting: 4 us at 60 s), which halves the file.
"""

import html
import json

import numpy as np

from . import review
from .plots import markers

__all__ = ['write_html']

_ROWS = ('position [mm]', 'velocity, whole cycles [mm/s]', 'raw velocity [mm/s]',
         'pressure [MPa]', 'reed opening')
# Records script errors in the page itself, so a headless browser's DOM dump shows them.
_ERRORS = """<script>
window.addEventListener('error', function (e) {
  var box = document.getElementById('js-errors');
  if (box) { box.textContent += (e.message || String(e)) + '\\n'; }
});
</script>"""
_STYLE = """<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; font-size: 0.85em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
td.l, th.l { text-align: left; }
#js-errors { color: #b00; white-space: pre; }
</style>"""


def _f32(values):
    return np.asarray(values, dtype=np.float32)


def _summary_table(summary):
    head = ('<tr><th>start [s]</th><th>end [s]</th><th class="l">change</th>'
            '<th class="l">status</th><th>far stop [s]</th><th>retracted [s]</th>'
            '<th>moving [s]</th><th>velocity [mm/s]</th><th>cycles</th></tr>')
    rows = []
    for seg in summary['segments']:
        sec = seg['seconds']
        v = seg['mean_velocity_m_s']
        cells = [f'{seg["t_start"]:.3f}', f'{seg["t_end"]:.3f}', seg['label'], seg['status'],
                 f'{sec["far"]:.3f}', f'{sec["retracted"]:.3f}', f'{sec["moving"]:.3f}',
                 '-' if v is None else f'{1e3 * v:.2f}', str(seg['cycles'])]
        rows.append('<tr>' + ''.join(
            f'<td class="l">{html.escape(c)}</td>' if i in (2, 3) else f'<td>{c}</td>'
            for i, c in enumerate(cells)) + '</tr>')
    peaks = ', '.join(f'{k} {1e-6 * v:.3f} MPa' for k, v in summary['peak_pressures_pa'].items())
    faults = ', '.join(f'{f["t"]:.3f} s {f["parameter"]}={f["value"]}'
                       for f in summary['faults']) or 'none'
    return (f'<p>{html.escape(summary["path"])}: '
            f'{"complete" if summary["complete"] else "truncated, recovered chunks"}; '
            f'{summary["duration_s"]:.3f} s of simulation time; peak pressures: {peaks}.</p>'
            f'<p>{html.escape(review.plant_timing_text(summary.get("plant", {})))}.</p>'
            f'<p>Faults injected: {html.escape(faults)}.</p>'
            f'<table>{head}{"".join(rows)}</table>')


def _figure(log, segs, marks):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    sh = review.shaft(log)
    fig = make_subplots(rows=len(_ROWS), cols=1, shared_xaxes=True, vertical_spacing=0.025,
                        row_heights=[2, 2, 1, 2, 1.5])

    def line(row, t, y, name, **kw):
        fig.add_trace(go.Scattergl(x=_f32(t), y=_f32(y), name=name, mode='lines',
                                   line=dict(width=1), **kw), row=row, col=1)

    line(1, sh.t, 1e3 * sh.x, 'shaft position')
    line(2, sh.t, 1e3 * review.cycle_averaged_velocity(sh, segs), 'velocity (whole cycles)')
    line(3, sh.t, 1e3 * sh.v, 'raw velocity', opacity=0.6)
    for name in review.PRESSURES:
        topic = log.topic(f'pressure/{name}')
        if topic is not None and len(topic):
            line(4, topic.stamp, 1e-6 * topic['fluid_pressure'], f'P {name}')
    valves = log.topic('valves')
    if valves is not None and len(valves):
        for i, name in enumerate(valves.names()):
            line(5, valves.stamp, valves['position'][:, i], name)
    trace = review.trace_columns(log)
    if trace:
        offset = trace['x_L'][0] - np.interp(trace['t'][0], sh.fine_t, sh.fine_x) \
            if len(sh.fine_t) else 0.0
        for seg in segs:
            t0, t1 = review.representative_window(seg)
            sel = (trace['t'] >= t0) & (trace['t'] <= t1)
            if sel.sum() < 2:
                continue
            tt = trace['t'][sel]
            kw = dict(legendgroup='trace', showlegend=seg is segs[0])
            line(1, tt, 1e3 * (trace['x_L'][sel] - offset), 'trace (every sub-sample)', **kw)
            line(4, tt, 1e-6 * trace['P_ch'][sel], 'trace P_ch', legendgroup='trace',
                 showlegend=False)
            line(5, tt, trace['r_out'][sel], 'trace discharge reed', legendgroup='trace',
                 showlegend=False)
    for t, label in marks:
        fig.add_vline(x=t, line=dict(color='firebrick', width=1, dash='dash'), row='all',
                      col=1)
        fig.add_annotation(x=t, y=1.0, yref='paper', text=label, showarrow=False,
                           textangle=-90, xanchor='left', yanchor='top',
                           font=dict(size=10, color='firebrick'))
    for row, title in enumerate(_ROWS, start=1):
        fig.update_yaxes(title_text=title, row=row, col=1, title_font=dict(size=11))
    fig.update_xaxes(title_text='simulation time [s]', row=len(_ROWS), col=1)
    fig.update_layout(height=1100, margin=dict(l=70, r=20, t=30, b=40),
                      legend=dict(orientation='h', y=-0.06), hovermode='x')
    return fig


def write_html(log, path, segs=None, summary=None):
    """Write the report page to ``path``."""
    from .report import summarize

    sh = review.shaft(log)
    segs = review.segments(log, sh) if segs is None else segs
    summary = summarize(log, segs) if summary is None else summary
    faults = [(f['t'], f['parameter'], f['value']) for f in summary['faults']]
    marks = markers(segs, sh.t[-1] - sh.t[0] if len(sh.t) else 1.0, faults)
    plot = _figure(log, segs, marks).to_html(include_plotlyjs=True, full_html=False,
                                             div_id='timeplots',
                                             config=dict(displaylogo=False, responsive=True))
    marks = json.dumps([{'t': t, 'label': label} for t, label in marks])
    page = (f'<!DOCTYPE html><html><head><meta charset="utf-8">'
            f'<title>{html.escape(summary["path"])}</title>{_ERRORS}{_STYLE}</head><body>'
            f'<h1>Actuator run</h1>{_summary_table(summary)}'
            '<p>Drag to zoom (double-click to reset); the trace lines hold every '
            'sub-sample in one window per segment.</p>'
            f'{plot}<script type="application/json" id="markers">{marks}</script>'
            '<div id="js-errors"></div></body></html>')
    with open(path, 'w', encoding='utf-8') as fh:
        fh.write(page)
