"""The sources flamespec's data and models rest on: key -> full citation, in one place.

Docstrings cite these keys with a tagged equation (``P&P eq. 12``, ``Ciddor 1996 eq. 4``); every output (the EXR
metadata of ``flamespec render``, ``flamespec color --json``) records the keys of the data and models that scene
actually used (:func:`used_by`), not the whole list.  ``docs/equations.md`` maps each equation to its function.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

__all__ = ["Reference", "REFERENCES", "DATA_KEYS", "cite", "citations", "citation_line", "used_by"]


@dataclass(frozen=True)
class Reference:
    """One source: authors, year, title, where it appeared, and its DOI (or URL) where it has one."""

    key: str
    authors: str
    year: int
    title: str
    where: str
    doi: str | None = None
    url: str | None = None

    def __str__(self) -> str:
        link = f" doi:{self.doi}" if self.doi else (f" {self.url}" if self.url else "")
        return f"{self.authors} ({self.year}). {self.title}. {self.where}.{link}"


_REFS = (
    Reference("P&P 2006", "Pegoraro, V., Parker, S. G.", 2006, "Physically-Based Realistic Fire Rendering",
              "Eurographics Workshop on Natural Phenomena (E. Galin, N. Chiba, eds.), 35-42",
              "10.2312/NPH/NPH06/035-042"),
    Reference("NIST ASD", "Kramida, A., Ralchenko, Yu., Reader, J., NIST ASD Team", 2024,
              "NIST Atomic Spectra Database (ver. 5.12)", "National Institute of Standards and Technology, "
              "Gaithersburg, MD", "10.18434/T4W30F"),
    Reference("HITRAN2020", "Gordon, I. E. et al.", 2022, "The HITRAN2020 molecular spectroscopic database",
              "J. Quant. Spectrosc. Radiat. Transfer 277, 107949", "10.1016/j.jqsrt.2021.107949"),
    Reference("TIPS 2017", "Gamache, R. R. et al.", 2017, "Total internal partition sums for 166 isotopologues of "
              "51 molecules important in planetary atmospheres", "J. Quant. Spectrosc. Radiat. Transfer 203, 70-87",
              "10.1016/j.jqsrt.2017.03.045"),
    Reference("TIPS 2021", "Gamache, R. R. et al.", 2021, "Total internal partition sums for the HITRAN2020 "
              "database", "J. Quant. Spectrosc. Radiat. Transfer 271, 107713", "10.1016/j.jqsrt.2021.107713"),
    Reference("TIPS 2025", "Gamache, R. R. et al.", 2025, "Total internal partition sums: TIPS-2025",
              "J. Quant. Spectrosc. Radiat. Transfer 345, 109568", "10.1016/j.jqsrt.2025.109568"),
    Reference("HAPI 2016", "Kochanov, R. V., Gordon, I. E., Rothman, L. S., Wcislo, P., Hill, C., Wilzewski, J. S.",
              2016, "HITRAN Application Programming Interface (HAPI): A comprehensive approach to working with "
              "spectroscopic data", "J. Quant. Spectrosc. Radiat. Transfer 177, 15-30",
              "10.1016/j.jqsrt.2016.03.005"),
    Reference("CODATA 2018", "Tiesinga, E., Mohr, P. J., Newell, D. B., Taylor, B. N.", 2021,
              "CODATA recommended values of the fundamental physical constants: 2018", "Rev. Mod. Phys. 93, 025010",
              "10.1103/RevModPhys.93.025010"),
    Reference("Peck & Reeder 1972", "Peck, E. R., Reeder, K.", 1972, "Dispersion of air",
              "J. Opt. Soc. Am. 62, 958-962", "10.1364/JOSA.62.000958"),
    Reference("Ciddor 1996", "Ciddor, P. E.", 1996, "Refractive index of air: new equations for the visible and "
              "near infrared", "Appl. Opt. 35, 1566-1573", "10.1364/AO.35.001566"),
    Reference("Gladstone & Dale 1863", "Gladstone, J. H., Dale, T. P.", 1863, "Researches on the refraction, "
              "dispersion, and sensitiveness of liquids", "Phil. Trans. R. Soc. Lond. 153, 317-343",
              "10.1098/rstl.1863.0014"),
    Reference("Saha 1920", "Saha, M. N.", 1920, "Ionization in the solar chromosphere", "Phil. Mag. 40, 472-488",
              "10.1080/14786441008636148"),
    Reference("Irwin 1981", "Irwin, A. W.", 1981, "Polynomial partition function approximations of 344 atomic and "
              "molecular species", "Astrophys. J. Suppl. 45, 621-633", "10.1086/190730"),
    Reference("Olivero & Longbothum 1977", "Olivero, J. J., Longbothum, R. L.", 1977, "Empirical fits to the "
              "Voigt line width: a brief review", "J. Quant. Spectrosc. Radiat. Transfer 17, 233-236",
              "10.1016/0022-4073(77)90161-3"),
    Reference("Weideman 1994", "Weideman, J. A. C.", 1994, "Computation of the complex error function",
              "SIAM J. Numer. Anal. 31, 1497-1518", "10.1137/0731077"),
    Reference("SciPy", "Virtanen, P. et al.", 2020, "SciPy 1.0: fundamental algorithms for scientific computing "
              "in Python (scipy.special.wofz / voigt_profile: the Faddeeva package of S. G. Johnson)",
              "Nature Methods 17, 261-272", "10.1038/s41592-019-0686-2"),
    Reference("Armstrong 1967", "Armstrong, B. H.", 1967, "Spectrum line profiles: the Voigt function",
              "J. Quant. Spectrosc. Radiat. Transfer 7, 61-88", "10.1016/0022-4073(67)90057-X"),
    Reference("Hilborn 1982", "Hilborn, R. C.", 1982, "Einstein coefficients, cross sections, f values, dipole "
              "moments, and all that", "Am. J. Phys. 50, 982-986", "10.1119/1.12937"),
    Reference("Rybicki & Lightman 1979", "Rybicki, G. B., Lightman, A. P.", 1979, "Radiative Processes in "
              "Astrophysics", "Wiley", "10.1002/9783527618170"),
    Reference("Simeckova et al. 2006", "Simeckova, M., Jacquemart, D., Rothman, L. S., Gamache, R. R., "
              "Goldman, A.", 2006, "Einstein A-coefficients and statistical weights for molecular absorption "
              "transitions in the HITRAN database", "J. Quant. Spectrosc. Radiat. Transfer 98, 130-155",
              "10.1016/j.jqsrt.2005.07.003"),
    Reference("Rothman et al. 1998", "Rothman, L. S. et al.", 1998, "The HITRAN molecular spectroscopic database "
              "and HAWKS: 1996 edition", "J. Quant. Spectrosc. Radiat. Transfer 60, 665-710",
              "10.1016/S0022-4073(98)00078-8"),
    Reference("Bohren & Huffman 1983", "Bohren, C. F., Huffman, D. R.", 1983, "Absorption and Scattering of Light "
              "by Small Particles", "Wiley", "10.1002/9783527618156"),
    Reference("Siegel & Howell 2002", "Siegel, R., Howell, J. R.", 2002, "Thermal Radiation Heat Transfer, 4th ed.",
              "Taylor & Francis"),
    Reference("Abramowitz & Stegun 1964", "Abramowitz, M., Stegun, I. A.", 1964, "Handbook of Mathematical "
              "Functions", "NBS Applied Mathematics Series 55"),
    Reference("Sharma et al. 1982", "Sharma, A., Kumar, D. V., Ghatak, A. K.", 1982, "Tracing rays through "
              "graded-index media: a new method", "Appl. Opt. 21, 984-987", "10.1364/AO.21.000984"),
    Reference("Born & Wolf 1999", "Born, M., Wolf, E.", 1999, "Principles of Optics, 7th ed.",
              "Cambridge University Press", "10.1017/CBO9781139644181"),
    Reference("Steck 2019", "Steck, D. A.", 2019, "Sodium D line data (revision 2.2.1)", "Los Alamos / Univ. of "
              "Oregon", url="http://steck.us/alkalidata"),
    Reference("Williams et al. 2005", "Williams, A., Barrus, S., Morley, R. K., Shirley, P.", 2005, "An efficient "
              "and robust ray-box intersection algorithm", "J. Graphics Tools 10(1), 49-54",
              "10.1080/2151237X.2005.10129188"),
    Reference("van den Bekerom & Pannier 2021", "van den Bekerom, D., Pannier, E.", 2021, "A discrete integral "
              "transform for rapid spectral synthesis", "J. Quant. Spectrosc. Radiat. Transfer 261, 107476",
              "10.1016/j.jqsrt.2020.107476"),
    Reference("Dalzell & Sarofim 1969", "Dalzell, W. H., Sarofim, A. F.", 1969, "Optical constants of soot and "
              "their application to heat-flux calculations", "J. Heat Transfer 91, 100-104", "10.1115/1.3580063"),
    Reference("Chang & Charalampopoulos 1990", "Chang, H., Charalampopoulos, T. T.", 1990, "Determination of the "
              "wavelength dependence of refractive indices of flame soot", "Proc. R. Soc. Lond. A 430, 577-591",
              "10.1098/rspa.1990.0107"),
    Reference("Hottel & Broughton 1932", "Hottel, H. C., Broughton, F. P.", 1932, "Determination of true "
              "temperature and total radiation from luminous gas flames", "Ind. Eng. Chem. Anal. Ed. 4, 166-175",
              "10.1021/ac50078a004"),
    Reference("McCaffrey 1979", "McCaffrey, B. J.", 1979, "Purely buoyant diffusion flames: some experimental "
              "results", "NBSIR 79-1910, National Bureau of Standards", url="https://doi.org/10.6028/NBS.IR.79-1910"),
    Reference("Taylor 1938", "Taylor, G. I.", 1938, "The spectrum of turbulence", "Proc. R. Soc. Lond. A 164, "
              "476-490", "10.1098/rspa.1938.0032"),
    Reference("FDS User's Guide", "McGrattan, K., Hostikka, S., McDermott, R., Floyd, J., Vanella, M.", 2023,
              "Fire Dynamics Simulator User's Guide, sixth edition (output file formats)",
              "NIST Special Publication 1019", "10.6028/NIST.SP.1019"),
    Reference("fdsreader", "FireDynamics group, Forschungszentrum Juelich", 2024, "fdsreader: Python reader for "
              "Fire Dynamics Simulator output", "Python package", url="https://github.com/FireDynamics/fdsreader"),
    Reference("CF 1.10", "Eaton, B. et al.", 2022, "NetCDF Climate and Forecast (CF) Metadata Conventions, "
              "version 1.10", "cfconventions.org",
              url="https://cfconventions.org/Data/cf-conventions/cf-conventions-1.10/cf-conventions.html"),
    Reference("US Standard Atmosphere 1976", "NOAA, NASA, USAF", 1976, "U.S. Standard Atmosphere, 1976 (mean "
              "molar mass of dry air M0 = 28.9644 kg/kmol)", "NOAA-S/T 76-1562, U.S. Government Printing Office",
              url="https://ntrs.nasa.gov/citations/19770009539"),
    Reference("Heskestad 1983", "Heskestad, G.", 1983, "Luminous heights of turbulent diffusion flames",
              "Fire Safety J. 5, 103-108", "10.1016/0379-7112(83)90002-7"),
    Reference("Babrauskas 1983", "Babrauskas, V.", 1983, "Estimating large pool fire burning rates",
              "Fire Technology 19, 251-261", "10.1007/BF02380810"),
    Reference("Mudan 1984", "Mudan, K. S.", 1984, "Thermal radiation hazards from hydrocarbon pool fires (the AGA "
              "1974 flame-tilt correlation, cos theta = u*^-1/2 for u* > 1)", "Prog. Energy Combust. Sci. 10, 59-80",
              "10.1016/0360-1285(84)90119-1"),
    Reference("Thomas 1963", "Thomas, P. H.", 1963, "The size of flames from natural fires",
              "9th Symposium (International) on Combustion, The Combustion Institute, 844-859",
              "10.1016/S0082-0784(63)80091-0"),
    Reference("Briggs 1975", "Briggs, G. A.", 1975, "Plume rise predictions (the 2/3 law, z = 1.6 F^1/3 x^2/3 / U)",
              "in Lectures on Air Pollution and Environmental Impact Analyses, American Meteorological Society, "
              "Boston, 59-111"),
    Reference("GRI-Mech 3.0", "Smith, G. P. et al.", 1999, "GRI-Mech 3.0", "Gas Research Institute",
              url="http://combustion.berkeley.edu/gri-mech/"),
    Reference("Cantera", "Goodwin, D. G., Speth, R. L., Moffat, H. K., Weber, B. W.", 2023, "Cantera: an "
              "object-oriented software toolkit for chemical kinetics, thermodynamics, and transport processes",
              "Version 3.0", "10.5281/zenodo.8137090"),
    Reference("Fialkov 1997", "Fialkov, A. B.", 1997, "Investigations on ions in flames",
              "Prog. Energy Combust. Sci. 23, 399-528", "10.1016/S0360-1285(97)00015-4"),
    Reference("CIE 015:2004", "CIE", 2004, "Colorimetry, 3rd edition", "CIE Publication 015:2004, Vienna"),
    Reference("IEC 61966-2-1", "IEC", 1999, "Multimedia systems and equipment - Colour measurement and management "
              "- Part 2-1: Default RGB colour space - sRGB", "International Electrotechnical Commission"),
    Reference("Hunt 2004", "Hunt, R. W. G.", 2004, "The Reproduction of Colour, 6th ed. (Hunt-Pointer-Estevez cone "
              "fundamentals)", "Wiley", "10.1002/0470024275"),
    Reference("Naka & Rushton 1966", "Naka, K. I., Rushton, W. A. H.", 1966, "S-potentials from colour units in "
              "the retina of fish (Cyprinidae)", "J. Physiol. 185, 536-555", "10.1113/jphysiol.1966.sp008001"),
    Reference("Irawan et al. 2005", "Irawan, P., Ferwerda, J. A., Marschner, S. R.", 2005, "Perceptually based tone "
              "mapping of high dynamic range image streams", "Eurographics Symposium on Rendering 2005, 231-242",
              "10.2312/EGWR/EGSR05/231-242"),
    Reference("Ferwerda et al. 1996", "Ferwerda, J. A., Pattanaik, S. N., Shirley, P., Greenberg, D. P.", 1996,
              "A model of visual adaptation for realistic image synthesis", "SIGGRAPH 96, 249-258",
              "10.1145/237170.237262"),
    Reference("Veach & Guibas 1995", "Veach, E., Guibas, L. J.", 1995, "Optimally combining sampling techniques "
              "for Monte Carlo rendering", "SIGGRAPH 95, 419-428", "10.1145/218380.218498"),
    Reference("Amanatides & Woo 1987", "Amanatides, J., Woo, A.", 1987, "A fast voxel traversal algorithm for ray "
              "tracing", "Eurographics 87, 3-10", "10.2312/egtp.19871000"),
    Reference("Vorba et al. 2014", "Vorba, J., Karlik, O., Sik, M., Ritschel, T., Krivanek, J.", 2014, "On-line "
              "learning of parametric mixture models for light transport simulation", "ACM TOG 33(4), 101",
              "10.1145/2601097.2601203"),
    Reference("Mueller et al. 2017", "Mueller, T., Gross, M., Novak, J.", 2017, "Practical path guiding for "
              "efficient light-transport simulation", "Computer Graphics Forum 36(4), 91-100", "10.1111/cgf.13227"),
    Reference("Shirley et al. 1996", "Shirley, P., Wang, C., Zimmerman, K.", 1996, "Monte Carlo techniques for "
              "direct lighting calculations", "ACM TOG 15(1), 1-36", "10.1145/226150.226151"),
    Reference("Hesterberg 1995", "Hesterberg, T.", 1995, "Weighted average importance sampling and defensive "
              "mixture distributions", "Technometrics 37(2), 185-194", "10.1080/00401706.1995.10484303"),
    Reference("Kay & Kajiya 1986", "Kay, T. L., Kajiya, J. T.", 1986, "Ray tracing complex scenes",
              "SIGGRAPH 86, Computer Graphics 20(4), 269-278", "10.1145/15886.15916"),
    Reference("Harris 1978", "Harris, F. J.", 1978, "On the use of windows for harmonic analysis with the discrete "
              "Fourier transform", "Proc. IEEE 66, 51-83", "10.1109/PROC.1978.10837"),
    Reference("colour-science", "Mansencal, T. et al.", 2024, "Colour: colour science for Python",
              "colour-science 0.4", "10.5281/zenodo.3757045"),
    Reference("Henyey & Greenstein 1941", "Henyey, L. G., Greenstein, J. L.", 1941, "Diffuse radiation in the "
              "galaxy", "Astrophys. J. 93, 70-83", "10.1086/144246"),
    Reference("Moller & Trumbore 1997", "Moller, T., Trumbore, B.", 1997, "Fast, minimum storage ray-triangle "
              "intersection", "J. Graphics Tools 2(1), 21-28", "10.1080/10867651.1997.10487468"),
    Reference("Verlet 1967", "Verlet, L.", 1967, "Computer \"experiments\" on classical fluids. I. "
              "Thermodynamical properties of Lennard-Jones molecules", "Phys. Rev. 159, 98-103",
              "10.1103/PhysRev.159.98"),
    Reference("PBRT 4", "Pharr, M., Jakob, W., Humphreys, G.", 2023, "Physically Based Rendering: From Theory to "
              "Implementation, 4th ed. (majorant-bounded medium traversal, ch. 11-14)", "MIT Press",
              url="https://pbr-book.org/4ed/"),
    Reference("McBride 2002", "McBride, B. J., Zehe, M. J., Gordon, S.", 2002, "NASA Glenn Coefficients for "
              "Calculating Thermodynamic Properties of Individual Species", "NASA/TP-2002-211556, NASA Glenn "
              "Research Center", url="https://ntrs.nasa.gov/citations/20020085330"),
    Reference("Cantera", "Goodwin, D. G., Speth, R. L., Moffat, H. K., Weber, B. W.", 2023, "Cantera: an "
              "object-oriented software toolkit for chemical kinetics, thermodynamics, and transport processes "
              "(version 3.x; equilibrium by Gibbs-energy minimisation)", "https://www.cantera.org",
              "10.5281/zenodo.8137090"),
    Reference("Alkemade 1982", "Alkemade, C. Th. J., Hollander, Tj., Snelleman, W., Zeegers, P. J. Th.", 1982,
              "Metal Vapours in Flames", "Pergamon Press, Oxford"),
    Reference("Huber & Herzberg 1979", "Huber, K. P., Herzberg, G.", 1979, "Molecular Spectra and Molecular "
              "Structure IV. Constants of Diatomic Molecules (as served by the NIST Chemistry WebBook)",
              "Van Nostrand Reinhold, New York", "10.1007/978-1-4757-0961-2"),
    Reference("Morse 1929", "Morse, P. M.", 1929, "Diatomic molecules according to the wave mechanics. II. "
              "Vibrational levels", "Phys. Rev. 34, 57-64", "10.1103/PhysRev.34.57"),
    # the three lifetimes below: journal, volume and page as cited in data/PROVENANCE.md; links are the ADS bibcodes
    # built from them (titles and pages not re-read in this session, see PROVENANCE.md "bands/")
    Reference("Brzozowski et al. 1976", "Brzozowski, J., Bunker, P., Elander, N., Erman, P.", 1976,
              "Predissociation rate and perturbations of the A, B, and C states of CH and CD",
              "Astrophys. J. 207, 414", url="https://ui.adsabs.harvard.edu/abs/1976ApJ...207..414B"),
    Reference("Naulin et al. 1988", "Naulin, C., Costes, M., Dorthe, G.", 1988, "Radiative lifetime of the C2 "
              "d3Pi_g (v'=0) state (supersonic beam measurement)", "Chem. Phys. Lett. 143, 496",
              url="https://ui.adsabs.harvard.edu/abs/1988CPL...143..496N"),
    Reference("German 1975", "German, K. R.", 1975, "Radiative and predissociative lifetimes of the v'=0, 1, and 2 "
              "levels of the A2Sigma+ state of OH and OD", "J. Chem. Phys. 63, 5252",
              url="https://ui.adsabs.harvard.edu/abs/1975JChPh..63.5252G"),
    # SrOH / CaOH band constants (H7c): read as quoted, each with its DOI, in stored copies of public code (a Julia
    # parameter file "MolParams", code-corpus id 33139595960; QuantumStates.jl; the DeMille-group MOT simulator);
    # the papers were not re-read: titles say what was taken. See data/PROVENANCE.md "bands/" (SrOH, CaOH)
    Reference("Nguyen et al. 2018", "Nguyen et al.", 2018, "SrOH X(000), A(000), B(000) rotational, spin-orbit "
              "constants and band origins (as quoted in the stored MolParams file)", "J. Mol. Spectrosc.",
              "10.1016/j.jms.2018.02.007"),
    Reference("Steimle et al. 1992", "Steimle et al.", 1992, "CaOH X and A state rotational and spin-orbit constants "
              "(as quoted in the stored MolParams file)", "J. Chem. Phys.", "10.1063/1.462007"),
    Reference("Li 1992", "Li et al.", 1992, "CaOH A2Pi - X2Sigma+ (000) band origin (as quoted in the stored MolParams "
              "file)", "J. Chem. Phys.", "10.1063/1.463322"),
    Reference("Bernath 1985", "Bernath et al.", 1985, "CaOH B2Sigma+ - X2Sigma+ (000) band origin (as quoted in the "
              "stored MolParams file)", "Astrophys. J.", "10.1086/162800"),
    Reference("Kozyryev et al. 2019", "Kozyryev, Steimle, Yu, Nguyen, Doyle", 2019, "Measured vibrational branching "
              "ratios of CaOH (A(000) -> X(000) 0.9521, as quoted in the DeMille-group simulator)",
              "New J. Phys. 21, 052002", "10.1088/1367-2630/ab19d7"),
    Reference("QuantumStates.jl", "christian-hh (GitHub)", 2025, "QuantumStates.jl molecular Hamiltonians: CaOH A(000), "
              "A(100) origins (A(100) from Coxon et al. 1996) and the CaOH A-X linewidth 2 pi x 6.4 MHz, commit "
              "ac025381", "GitHub", url="https://github.com/christian-hh/QuantumStates.jl"),
    Reference("DeMille-group MOT simulator", "SrFDeMilleGroup (GitHub)", 2024, "minimumWorkingExampleMOTSimulator: "
              "CaOHVariables.jl, SrOHVariables.jl (wavelengths, linewidths, branching ratios), commit 487815bd",
              "GitHub", url="https://github.com/SrFDeMilleGroup/minimumWorkingExampleMOTSimulator"),
    # CH*/OH* yields (H7c): the excited-species reactions of FFCM-1, as stored in the RMG-database library
    # "FFCM1(excited)" (code-corpus id 31256650594); spectra.chemiluminescence_yields
    Reference("FFCM-1 2016", "Smith, G. P., Tao, Y., Wang, H.", 2016, "Foundational Fuel Chemistry Model Version 1.0 "
              "(FFCM-1); its CH*/OH* excited-species reactions", "Stanford University (web release)",
              url="http://nanoenergy.stanford.edu/ffcm1"),
)

#: key -> :class:`Reference`.
REFERENCES: dict[str, Reference] = {r.key: r for r in _REFS}


def cite(key: str) -> str:
    """The full citation of ``key`` (KeyError naming the known keys if there is none)."""
    try:
        return str(REFERENCES[key])
    except KeyError:
        raise KeyError(f"no reference {key!r}; known: {', '.join(REFERENCES)}") from None


def citations(keys: Iterable[str]) -> dict[str, str]:
    """key -> full citation, for the given keys (in order, without repeats)."""
    return {k: cite(k) for k in dict.fromkeys(keys)}


def citation_line(keys: Iterable[str]) -> str:
    """The citations of ``keys`` on one line, ``[key] citation | [key] citation`` (for EXR/PNG text metadata)."""
    return " | ".join(f"[{k}] {v}" for k, v in citations(keys).items())


#: The keys that are bundled data sets (line lists, partition functions), as opposed to models and methods.
DATA_KEYS = ("NIST ASD", "HITRAN2020", "TIPS 2017", "TIPS 2021", "TIPS 2025")

_ALWAYS = ("P&P 2006", "CODATA 2018", "CIE 015:2004")
_SOOT = ("Dalzell & Sarofim 1969",)
_ATOMS = ("NIST ASD", "Saha 1920", "Hilborn 1982", "Olivero & Longbothum 1977", "Weideman 1994", "SciPy",
          "Fialkov 1997")
_MOLECULES = ("HITRAN2020", "TIPS 2025", "TIPS 2017", "TIPS 2021", "Simeckova et al. 2006", "Olivero & Longbothum 1977",
              "Weideman 1994", "SciPy")
#: molecular band systems (flamespec.spectra.bands): constants, line model, Franck-Condon factors, line strengths
_BANDS = ("Huber & Herzberg 1979", "Morse 1929", "Simeckova et al. 2006", "Brzozowski et al. 1976",
          "Naulin et al. 1988", "German 1975", "Nguyen et al. 2018", "Steimle et al. 1992", "Li 1992",
          "Bernath 1985", "Kozyryev et al. 2019", "QuantumStates.jl", "DeMille-group MOT simulator",
          "Olivero & Longbothum 1977", "Weideman 1994", "SciPy")
#: non-LTE chemiluminescent emitters: the band data (the non-equilibrium emission model is documented in
#: flamespec.spectra.chemiluminescence)
_CHEMILUMINESCENCE = _BANDS


def used_by(absorber_names: Iterable[str], reports=(), *, mode: str = "spectral", refraction: bool = False,
            scattering: bool = False, meshes: bool = False, display: bool = True,
            soot_model: str = "dalzell-sarofim") -> tuple[str, ...]:
    """The reference keys of what one computation used: the data of the absorbers present, the models switched on.

    Parameters
    ----------
    absorber_names : names of the absorbers that were marched ("Na I", "H2O", "soot")
    reports : per-absorber reports (objects with ``name`` and ``kind`` in "atom", "molecule", "band",
        "chemiluminescence", "soot"); when given
        they decide each absorber's kind, else a name with a roman ion stage is an atom and "soot" is soot
    mode, refraction, scattering, meshes, display : which models ran
    soot_model : "dalzell-sarofim" or "chang-charalampopoulos"
    """
    kinds = {r.name: r.kind for r in reports}
    keys: list[str] = list(_ALWAYS)
    for name in absorber_names:
        kind = kinds.get(name) or ("soot" if name == "soot" else
                                   "atom" if name.split()[-1].strip("IVX") == "" and " " in name else "molecule")
        if kind == "soot":
            keys += ["Chang & Charalampopoulos 1990"] if soot_model.startswith("chang") else list(_SOOT)
        elif kind == "atom":
            keys += _ATOMS
        elif kind == "molecule":
            keys += _MOLECULES
        elif kind == "band":
            keys += _BANDS
        elif kind == "chemiluminescence":
            keys += _CHEMILUMINESCENCE
    if refraction:
        keys += ["Ciddor 1996", "Gladstone & Dale 1863", "Verlet 1967"]
    if scattering:
        keys += ["Henyey & Greenstein 1941"]
    if meshes:
        keys += ["Moller & Trumbore 1997", "Veach & Guibas 1995", "Amanatides & Woo 1987", "Shirley et al. 1996",
                 "Hesterberg 1995", "Kay & Kajiya 1986"]
    if display:
        keys += ["Hunt 2004", "Naka & Rushton 1966", "IEC 61966-2-1", "Irawan et al. 2005", "Ferwerda et al. 1996"]
    return tuple(dict.fromkeys(keys))
