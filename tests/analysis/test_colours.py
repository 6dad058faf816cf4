"""One table of state colours: every flight state has its figure and replay colours there."""

from skysurf.agent.states import SoarState
from skysurf.analysis import plots, replay
from skysurf.analysis.colours import STATE_COLOURS


def test_every_state_has_one_entry_that_figures_and_replay_read():
    assert set(STATE_COLOURS) == set(SoarState)
    for state, c in STATE_COLOURS.items():
        assert plots.STATE_COLOURS[state.value] == c.figure
        assert replay.STATE_COLORS[state.value] == c.tacview
    figure = [c.figure for c in STATE_COLOURS.values()]
    assert len(set(figure)) == len(figure)  # each state its own colour in the figures
