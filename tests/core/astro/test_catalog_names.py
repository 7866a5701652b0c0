"""Catalog loading, importers and star-name resolution."""

from __future__ import annotations

import numpy as np
import pytest
from starcal.astro.catalog import HIPPARCOS_EPOCH_JD_TT, read_csv, read_os_bsc
from starcal.astro.names import display_name, names_table, resolve_hip
from starcal.astro.stars import default_catalog, resolve_targets
from starcal.errors import InputError, UnknownStarError


@pytest.mark.parametrize("name", ["HIP 11767", "hip11767", "11767", "Polaris", "polaris", "alpha UMi",
                                  "α UMi", "alf UMi", "1 UMi", "勾陈一"])
def test_polaris_by_every_name(name):
    assert resolve_hip(name) == 11767


@pytest.mark.parametrize("name,hip", [("Sirius", 32349), ("天狼星", 32349), ("织女一", 91262),
                                      ("α Lyr", 91262), ("beta Ori", 24436), ("Cor Caroli", 63125),
                                      ("α² CVn", 63125), ("alpha2 CVn", 63125), ("北极二", 72607)])
def test_common_bright_stars(name, hip):
    assert resolve_hip(name) == hip


def test_every_display_name_names_its_own_star_back():
    """A label the planner sends and the server resolves must be the same star: two Hipparcos
    stars are both "Sabik" in the names table (η Oph, η Ser); only one can keep the name."""
    wrong = {hip: display_name(hip) for hip in names_table()
             if resolve_hip(display_name(hip)) != hip}
    assert not wrong
    assert (display_name(84012), display_name(89962)) == ("Sabik", "η Ser")
    assert resolve_hip("η Ser") == 89962


def test_unknown_name_lists_close_matches():
    with pytest.raises(UnknownStarError) as info:
        resolve_hip("Polarsi")
    assert "Polaris (HIP 11767)" in info.value.suggestions
    assert "Did you mean" in str(info.value)


def test_resolve_targets_reports_every_bad_target_by_field():
    with pytest.raises(InputError) as info:
        resolve_targets(["Polaris", "Vgea", "Altair", "no such star"])
    fields = [p.field for p in info.value.problems]
    assert fields == ["sightings[1].target", "sightings[3].target"]


def test_default_catalog_is_hipparcos2_to_hp_6_5():
    cat = default_catalog()
    assert 7000 < len(cat) < 9000
    assert np.nanmax(cat.mag) <= 6.5
    assert np.all(cat.epoch_jd_tt == HIPPARCOS_EPOCH_JD_TT)
    polaris = cat.take([cat.index_of_hip(11767)])
    assert polaris.label[0] == "Polaris"
    assert np.degrees(polaris.dec_rad[0]) == pytest.approx(89.2641, abs=1e-3)


def test_os_bsc_astrometry_equals_hip2(data_dir):
    text = (data_dir / "os-bright-star-catalog/os-bright-star-catalog-hip.utf8").read_text("utf-8")
    osbsc, names = read_os_bsc(text)
    assert len(osbsc) > 5000
    hip2 = default_catalog(99.0)
    pos = {h: i for i, h in enumerate(hip2.hip)}
    common = [i for i, h in enumerate(osbsc.hip) if h in pos]
    assert len(common) > 4500
    j = np.array([pos[osbsc.hip[i]] for i in common])
    a, b = osbsc.take(np.array(common)), hip2.take(j)
    # the ReadMe: Hipparcos-2 primary, Hipparcos-1 "occasional backup"; most rows identical
    same = (np.abs(a.ra_rad - b.ra_rad) < 1e-9) & (np.abs(a.dec_rad - b.dec_rad) < 1e-9)
    assert same.mean() > 0.95
    same_pm = np.abs(a.pmra_cosdec_masyr - b.pmra_cosdec_masyr) < 0.01
    assert same_pm.mean() > 0.95
    assert any(n["proper_name"] == "Polaris" and n["hip"] == 11767 for n in names)


def test_os_bsc_bad_line_is_named():
    with pytest.raises(InputError) as info:
        read_os_bsc("    88  00_01_04.5982692  -48_48_35.492919  not-a-number  -0.85\n")
    assert info.value.problems[0].field == "line 1"


def test_csv_import_and_errors():
    cat = read_csv(
        "hip,name,ra_deg,dec_deg,pmra_cosdec_masyr\n11767,Polaris,37.95,89.26,44.5\n,Test,10,-5,\n"
    )
    assert len(cat) == 2 and cat.label.tolist() == ["Polaris", "Test"]
    assert cat.pmra_cosdec_masyr.tolist() == [44.5, 0.0]
    with pytest.raises(InputError) as info:
        read_csv("ra_deg,dec_deg\n10,95\nabc,1\n")
    assert [p.field for p in info.value.problems] == ["row 2.dec_deg", "row 3.ra_deg"]
    with pytest.raises(InputError, match="unknown CSV column"):
        read_csv("ra_deg,dec_deg,vmag\n1,2,3\n")
