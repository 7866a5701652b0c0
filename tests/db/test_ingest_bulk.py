"""The bulk ingest path (db/sightings.py) on SQLite and PostgreSQL: instants in any zone stored
as the same UTC instant whatever the database session's time zone, values bit for bit, the
foreign keys still enforced on every row, and a batch either stored whole or not at all."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta

import pytest
from sqlalchemy import func, select, text
from sqlalchemy.exc import IntegrityError
from starcal.db import audit, sightings
from starcal.db import models as m
from starcal.exchange import SightingIn


class Actor:
    def __init__(self, user: m.User):
        self.user_id, self.username, self.api_key_id = user.id, user.username, None


@pytest.fixture(scope="module")
def observer(database):
    with database.session() as s:
        return Actor(audit.create(s, None, m.User(username="bulk", role="observer", password_hash="x")))


def _session(s, actor) -> m.ObservationSession:
    return audit.create(s, actor, m.ObservationSession(method="time_angle", observer_id=actor.user_id,
                                                      options={}))


def _items(n: int, tag: str, utc: str = "2024-05-01T20:00:00.123456+08:00"):
    raws = [{"target": "Vega", "utc": utc, "azimuth_deg": 0.1 + 0.2 + k, "elevation_deg": 45.000000000000014,
             "client_id": f"{tag}-{k}"} for k in range(n)]
    return [(SightingIn.model_validate(r), r) for r in raws]


def test_instants_are_stored_as_utc_whatever_the_database_time_zone(database, observer):
    with database.session() as s:
        if s.get_bind().dialect.name == "postgresql":
            s.execute(text("SET LOCAL TIME ZONE 'America/St_Johns'"))  # UTC−3:30 or −2:30
        sess = _session(s, observer)
        out = sightings.add_sightings(s, observer, sess, _items(3, "tz"))
        s.commit()
        sid = sess.id
    want = datetime(2024, 5, 1, 12, 0, 0, 123456, tzinfo=UTC)
    assert [row["utc"].astimezone(UTC) for row, _ in out] == [want] * 3
    with database.session() as s:
        got = sightings.list_sightings(s, sid)
        assert [g.utc for g in got] == [want] * 3
        assert [g.azimuth_deg for g in got] == [0.1 + 0.2 + k for k in range(3)]
        assert {g.elevation_deg for g in got} == {45.000000000000014}
        assert all(abs(g.created_at - datetime.now(UTC)) < timedelta(hours=1) for g in got)
        assert got[0].raw["utc"] == "2024-05-01T20:00:00.123456+08:00"


def test_every_row_is_checked_against_its_session_and_a_failed_batch_leaves_nothing(database, observer):
    """The bulk path keeps the foreign keys: a session that does not exist is refused by the
    database itself, and nothing of the batch is stored."""
    with database.session() as s:
        ghost = m.ObservationSession(id=987654, method="time_angle", observer_id=observer.user_id,
                                     options={})  # never flushed: not in the database
        with pytest.raises(IntegrityError):
            sightings.add_sightings(s, observer, ghost, _items(50, "ghost"))
            s.flush()
        s.rollback()
    with database.session() as s:
        assert s.scalar(select(func.count()).select_from(m.Sighting)
                        .where(m.Sighting.session_id == 987654)) == 0


def test_an_unknown_author_is_refused_on_every_row(database, observer):
    class Nobody:
        user_id, username, api_key_id = 876543, "nobody", None

    with database.session() as s:
        sess = _session(s, observer)
        s.commit()
        with pytest.raises(IntegrityError):
            sightings.add_sightings(s, Nobody(), sess, _items(20, "nobody"))
            s.flush()
        s.rollback()
        assert s.scalar(select(func.count()).select_from(m.Sighting)
                        .where(m.Sighting.session_id == sess.id)) == 0


def test_two_batches_in_one_transaction(database, observer):
    with database.session() as s:
        sess = _session(s, observer)
        first = sightings.add_sightings(s, observer, sess, _items(5, "a"))
        second = sightings.add_sightings(s, observer, sess, _items(5, "a") + _items(5, "b"))
        s.commit()
        assert [now for _, now in first] == [True] * 5
        assert [now for _, now in second] == [False] * 5 + [True] * 5
        assert len(sightings.list_sightings(s, sess.id)) == 10
