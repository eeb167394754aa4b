"""The reference registry: every key cites a full source, and outputs name only what a computation used."""

from flamespec.references import REFERENCES, cite, used_by


def test_every_reference_is_complete():
    for key, ref in REFERENCES.items():
        assert ref.key == key and ref.authors and ref.title and ref.where and 1800 < ref.year < 2100
        # books and standards without a DOI name their publisher
        assert ref.doi or ref.url or key in ("CIE 015:2004", "IEC 61966-2-1", "Siegel & Howell 2002",
                                             "Abramowitz & Stegun 1964", "Alkemade 1982",
                                             "Briggs 1975")
        assert str(ref).startswith(ref.authors)


def test_used_by_names_only_the_data_a_scene_used():
    soot = used_by(["soot"], mode="xyz")
    assert "Dalzell & Sarofim 1969" in soot and "NIST ASD" not in soot and "HITRAN2020" not in soot
    na = used_by(["Na I", "soot"])
    assert "NIST ASD" in na and "Saha 1920" in na and "HITRAN2020" not in na
    h2o = used_by(["H2O"], refraction=True)
    assert "HITRAN2020" in h2o and "Ciddor 1996" in h2o and "NIST ASD" not in h2o
    assert "Chang & Charalampopoulos 1990" in used_by(["soot"], soot_model="chang-charalampopoulos")


def test_cite_gives_the_doi():
    assert "10.1364/AO.35.001566" in cite("Ciddor 1996")
