"""Per-scene spectral tables: the one place the renderer calls the spectroscopy.

From absorber fields (a volume's temperature and densities) this module decides which absorbers the scene needs (species with
a non-zero density that have lines in the rendered wavelength range, soot where f_v > 0 -- everything else is
left out and reported), computes their absorption cross-sections per particle on a spectral grid refined around
optically thick lines, tabulates absorption and Kirchhoff emission over the scene's temperature range, and
hands the ray-marcher a :class:`~flamespec.transport.medium.Medium`.

Model (Pegoraro & Parker 2006, eqs. 4-12), per absorber a and fine spectral bin k:

* kappa_a(T, k) = bin-averaged cross-section per particle (:func:`flamespec.spectra.spectrum.species_table`) [m^2],
  or the soot absorption coefficient per unit volume fraction (P&P eq. 5) [m^-1];
* emission_a(T, k) = kappa_a(T, k) * B_k(T), B_k the exact bin average of Planck's law (P&P eq. 6) -- Kirchhoff's
  law in LTE (P&P eq. 4).  The product of bin averages equals the average of the product to the extent that B is
  constant over a bin: the grid is refined to sub-nm bins around lines, where kappa varies fastest;
* weights: number density of each ion stage, from the element's total density and the Saha balance
  (:mod:`flamespec.spectra.populations`) with the scene's background electron density; f_v for soot.
* molecular band systems (:mod:`flamespec.spectra.bands`: "CH", "C2", "OH") are absorbers like the atoms, their
  rotational lines deposited into the same bins (weight: the molecule's density; Kirchhoff emission);
* non-LTE emitters (:mod:`flamespec.spectra.chemiluminescence`: "CH*", "C2*", "OH*"; weight: the excited state's
  density) have kappa_a = 0 and emission_a = the emission per excited molecule, p_u A h c nu / (4 pi) deposited
  [W sr^-1 m^-1], not kappa B: :attr:`SceneSpectra.non_lte` names them, ``SpectralOptions.chemiluminescence``
  switches them off.

Temperature tables: line cross-sections are evaluated on ``n_temperatures_lines`` nodes uniform in 1/T (they vary
smoothly: Boltzmann factors and Doppler widths) and interpolated linearly in 1/T onto ``n_temperatures`` nodes,
on which the steep Planck factor is evaluated exactly.  The marcher interpolates linearly in T between those.

Two channel kinds (the paper's two modes):

* ``spectral``: the marcher integrates every fine bin; :meth:`SceneSpectra.radiance_to_XYZ` integrates the
  radiance against the CIE 1931 colour-matching functions (exact bin integrals, K_m = 683 lm W^-1);
* ``xyz``: the paper's fast mode (§3.6): absorption and emission are projected on X, Y, Z *before* the march,
  kappa_c = sum_k kappa_k w_kc / sum_k w_kc, j_c = K_m sum_k j_k w_kc (w_kc = integral of cmf_c over bin k), so
  the marched radiance is XYZ directly.  Exact for an optically thin medium; its error for real flames is
  measured in ``benchmarks/``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from flamespec.databases import catalogue as cat
from flamespec.errors import OptionError, UnknownSpeciesError, ValidationError
from flamespec.optics.colorimetry import cmf_bin_weights, radiance_to_XYZ
from flamespec.optics.saha_split import saha_split
from flamespec.species_names import format_spectrum, is_element
from flamespec.spectra import bundled
from flamespec.spectra.bands import band_species, is_band_species
from flamespec.spectra.chemiluminescence import emitter, is_emitter
from flamespec.spectra.cross_sections import species_table
from flamespec.spectra.deposit import PROFILES
from flamespec.spectra.grid import SpectralGrid
from flamespec.spectra.planck import planck_radiance_band
from flamespec.spectra.refinement import refine_around_lines, suggest_refinement
from flamespec.spectra.soot import SOOT_MODELS, soot_absorption_coefficient
from flamespec.validate import require_bool, require_choice, require_int, require_number

__all__ = ["SpectralOptions", "AbsorberReport", "SceneSpectra", "absorber_fields", "scene_spectra",
           "temperature_nodes", "xyz_projection", "kirchhoff_emission", "DEFAULT_ELECTRON_DENSITY"]

#: Accepted number of display bins: 3 (the XYZ fast mode has 3 channels) to 1e5 (0.005 nm over the visible).
BINS_RANGE = (3, 100_000)
#: Accepted wavelength range [m]: far UV to far IR (the colour of a render needs only 360-830 nm).
WAVELENGTH_LIMITS = (50e-9, 1e-3)

#: Deposition window of band-system lines [Voigt HWHMs]: their Lorentz width is natural only (gamma_L / w_V < 1e-3
#: in flames) and the Doppler core is exp(-ln2 N^2) = 0 there, so the profile mass beyond 30 HWHM is
#: < (2/pi) 1e-3 / 30 ~ 2e-5 of each line (was 1000 HWHM, < 6e-7, and 30x the cost: the Sr flame's 12k SrOH lines
#: took 366 s to tabulate on its refined grid).
BAND_WING_CUTOFF = 30.0

#: Background electron density of a hydrocarbon flame [m^-3]: chemi-ionisation gives 1e15-1e18 m^-3 in the
#: reaction zone (Fialkov 1997, Prog. Energy Combust. Sci. 23, 399, §3); 1e16 m^-3 is a mid value.
DEFAULT_ELECTRON_DENSITY = 1e16


@dataclass(frozen=True)
class SpectralOptions:
    """How the scene's spectra are computed.

    Attributes
    ----------
    bins : number of display bins over ``wavelength_range``
    wavelength_range : (min, max) vacuum wavelength [m]; the CIE 1931 CMFs are tabulated 360-830 nm
    profile : line shape ("voigt", "gaussian", "lorentz", "box")
    cull_epsilon : relative line-culling bound (None or 0: keep every line that reaches the grid)
    refine : resolve optically thick lines on a fine local grid
    tau_threshold : line-centre optical depth (along the longest path) above which a line is resolved
    tau_threshold_bands : the same for the rotational lines of band systems ("CaOH", "SrOH", "CH", ...): 10^4
        lines per system, thin on average over a bin, well served by their bin averages (atomic lines are not:
        refinement off costs the Na and Li flames 18-19 % rel L2).  docs/benchmarks.md §2, "Line refinement": at
        the examples' grid 64, 96x96 px, against 0.01 everywhere (the old default: Ca 14,050 / Sr 30,440
        channels, 40-109 / 178 s of tables + march, load 2-4), 0.1 gives the Sr flame 4,889 channels, 10 s,
        0.42 % rel L2, max dE00 0.14 (0.3: 256 channels, 1.7 s, 0.47 %, but max dE00 4.6 in fringe pixels at
        1e-5 of the peak luminance); the Ca flame refines no CaOH line at 0.1: 199 channels, 2.5 s instead of
        40 s, 0.14 % rel L2, max dE00 1.7 in 10 fringe pixels at 4e-6 of the peak (grid 32: 0.27 % rel L2, max
        dE00 0.24 against tau 1e-3 everywhere, 86,781 channels)
    refine_resolution : core spacing of the refined grid as a fraction of the line's Voigt HWHM
    n_temperatures : table nodes for the emission (uniform in 1/T)
    n_temperatures_lines : nodes on which line cross-sections are evaluated (uniform in 1/T)
    electron_density_background : electrons from the flame's chemi-ionisation [m^-3] (Saha balance)
    soot_model : optical constants of soot ("dalzell-sarofim" or "chang-charalampopoulos")
    chemiluminescence : tabulate the non-LTE excited emitters ("CH*", "C2*", "OH*") a scene carries; False leaves
        them out (reported in ``skipped``), which gives exactly the spectra of a scene without them
    """

    bins: int = 80
    wavelength_range: tuple[float, float] = (360e-9, 830e-9)
    profile: str = "voigt"
    cull_epsilon: float | None = 1e-4
    refine: bool = True
    tau_threshold: float = 0.01
    tau_threshold_bands: float = 0.1
    refine_resolution: float = 0.1
    n_temperatures: int = 1024
    n_temperatures_lines: int = 48
    electron_density_background: float = DEFAULT_ELECTRON_DENSITY
    soot_model: str = "dalzell-sarofim"
    chemiluminescence: bool = True

    def __post_init__(self):
        require_int("bins", self.bins, *BINS_RANGE, what="an integer number of spectral bins")
        try:
            lo, hi = (float(x) for x in self.wavelength_range)
        except (TypeError, ValueError):
            raise OptionError("wavelength_range", self.wavelength_range, "(min, max) in m") from None
        wl_lo, wl_hi = WAVELENGTH_LIMITS
        if not (wl_lo <= lo < hi <= wl_hi):
            raise OptionError("wavelength_range", self.wavelength_range,
                              f"(min, max) with {wl_lo:g} m <= min < max <= {wl_hi:g} m")
        object.__setattr__(self, "wavelength_range", (lo, hi))
        require_choice("profile", self.profile, PROFILES)
        if self.cull_epsilon is not None:
            eps = require_number("cull_epsilon", self.cull_epsilon, 0.0, 1.0, hi_open=True,
                                 what="a relative culling bound")
            # the one place "0 means off" is decided: no culling is None from here on
            object.__setattr__(self, "cull_epsilon", eps if eps > 0 else None)
        require_bool("refine", self.refine)
        require_number("tau_threshold", self.tau_threshold, 0.0, None, lo_open=True)
        require_number("tau_threshold_bands", self.tau_threshold_bands, 0.0, None, lo_open=True)
        require_number("refine_resolution", self.refine_resolution, 0.0, 10.0, lo_open=True)
        require_int("n_temperatures", self.n_temperatures, 2, 1 << 16)
        require_int("n_temperatures_lines", self.n_temperatures_lines, 2, 1 << 12)
        require_number("electron_density_background", self.electron_density_background, 0.0, None,
                       what="an electron density in m^-3")
        require_choice("soot_model", self.soot_model, SOOT_MODELS)
        require_bool("chemiluminescence", self.chemiluminescence)


@dataclass(frozen=True)
class AbsorberReport:
    """What preprocessing did for one absorber."""

    name: str
    kind: str                 # "atom", "molecule" (HITRAN), "band" (LTE band system), "chemiluminescence", "soot"
    n_lines_total: int = 0
    n_lines_kept: int = 0
    cull_bound: float = 0.0
    n_lines_refined: int = 0
    seconds: float = 0.0


@dataclass(frozen=True)
class SceneSpectra:
    """Absorption and emission tables of a scene's absorbers on a (refined) spectral grid.

    Attributes
    ----------
    grid : :class:`~flamespec.spectra.spectrum.SpectralGrid` (fine bins, with ``parent`` -> display bins)
    temperature : (nT,) table nodes [K]
    names : absorber names, e.g. ("Na I", "soot")
    kappa : (nA, nT, nF) absorption per unit weight [m^2 for species (per m^-3), m^-1 for soot (per f_v)]; 0 for
        the non-LTE emitters
    emission : (nA, nT, nF) kappa * B [W m^-3 sr^-1 m^-1 per unit weight] (Kirchhoff, LTE); for a non-LTE emitter
        (:attr:`non_lte`) the emission per excited molecule [W sr^-1 m^-1], no Planck factor
    cmf : (nF, 3) integrals of the CIE 1931 CMFs over each fine bin [m]
    skipped : absorbers left out, with the reason
    report : per-absorber :class:`AbsorberReport`
    seconds : preprocessing wall time [s]
    """

    grid: object
    temperature: np.ndarray
    names: tuple[str, ...]
    kappa: np.ndarray
    emission: np.ndarray
    cmf: np.ndarray
    skipped: dict[str, str] = field(default_factory=dict)
    report: tuple[AbsorberReport, ...] = ()
    seconds: float = 0.0

    @property
    def n_bins(self) -> int:
        return int(self.cmf.shape[0])

    @property
    def non_lte(self) -> tuple[str, ...]:
        """Absorbers emitting without the Boltzmann assumption (chemiluminescence: kappa 0, emission given)."""
        return tuple(r.name for r in self.report if r.kind == "chemiluminescence")

    def channel_tables(self, mode: str = "spectral") -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """The marcher's channels: ``(kappa, emission, channel_axis)``, each (nA, nT, nC), for ``mode``.

        ``spectral``: the fine bins (axis: bin-centre wavelengths [m]); ``xyz``: P&P §3.6's projection on the
        CIE 1931 colour-matching functions before the march (no axis), see :func:`xyz_projection`.
        """
        if mode == "spectral":
            return self.kappa, self.emission, self.grid.centers
        if mode == "xyz":
            kappa, emission = xyz_projection(self.kappa, self.emission, self.cmf)
            return kappa, emission, None
        raise ValidationError(f"unknown render mode {mode!r}; expected 'spectral' or 'xyz'")

    def background_channels(self, spectral_radiance: float | np.ndarray, mode: str) -> np.ndarray:
        """A background spectral radiance [W m^-2 sr^-1 m^-1] (scalar or per fine bin) as marcher channels."""
        b = np.broadcast_to(np.asarray(spectral_radiance, dtype=float), (self.n_bins,))
        return radiance_to_XYZ(b, self.cmf) if mode == "xyz" else np.array(b)

    def radiance_to_XYZ(self, radiance, mode: str = "spectral") -> np.ndarray:
        """Marched radiance (..., channels) -> absolute CIE XYZ (Y in cd m^-2)."""
        L = np.asarray(radiance, dtype=float)
        if mode == "xyz":
            return L
        return radiance_to_XYZ(L, self.cmf)

    def display_radiance(self, radiance) -> np.ndarray:
        """Fine-bin radiance -> radiance averaged over the display bins (for spectral EXR channels and plots)."""
        return self.grid.to_display(radiance)


def kirchhoff_emission(absorption, edges, T) -> np.ndarray:
    """Emission of a medium in LTE from its absorption, bin by bin: ``j_k = kappa_k B_k(T)`` (P&P eq. 4, Kirchhoff).

    Parameters
    ----------
    absorption : array_like, shape (..., nT, nF) or (..., nF)
        Absorption coefficient (or cross-section, or per-unit-weight absorption) on the bins of ``edges``.
    edges : array_like, shape (nF + 1,)
        Bin edges [m].
    T : float or array_like, shape (nT,)
        Temperature(s) [K] (the second-to-last axis of ``absorption`` when an array).

    Returns
    -------
    ndarray
        ``absorption * B``, with ``B`` the exact bin average of Planck's law (P&P eq. 6,
        :func:`flamespec.spectra.planck.planck_radiance_band`) [W m^-2 sr^-1 m^-1 per unit of ``absorption`` x m].
        The product of bin averages equals the average of the product to the extent that B is constant over a bin
        (the grid is refined around lines, where kappa varies fastest).
    """
    return np.asarray(absorption, dtype=float) * planck_radiance_band(edges, T)


def xyz_projection(kappa, emission, cmf_weights) -> tuple[np.ndarray, np.ndarray]:
    """P&P §3.6's fast mode: absorption and emission projected on X, Y, Z before the march.

    ``kappa_c = sum_k kappa_k w_kc / sum_k w_kc`` and ``j_c = K_m sum_k j_k w_kc``: exact for an optically thin
    medium (its error for real flames is in ``benchmarks/results/xyz_mode.md``).

    Parameters
    ----------
    kappa, emission : array_like, shape (..., nF)
    cmf_weights : array_like, shape (nF, 3)

    Returns
    -------
    (kappa_xyz, emission_xyz), each shape (..., 3)
    """
    w = np.asarray(cmf_weights, dtype=float)
    wsum = w.sum(axis=0)
    kappa_xyz = (np.asarray(kappa, dtype=float) @ w) / np.where(wsum > 0, wsum, 1.0)
    return kappa_xyz, radiance_to_XYZ(emission, w)


def temperature_nodes(T_min: float, T_max: float, n: int) -> np.ndarray:
    """``n`` nodes uniform in 1/T spanning [T_min, T_max] [K] exactly (ascending)."""
    T_min, T_max = float(T_min), float(T_max)
    if not (T_min > 0 and np.isfinite(T_max)):
        raise ValidationError(f"table temperatures must be > 0 K (got min {T_min} K): the renderer's tables "
                              f"are built on 1/T; give the volume's empty cold cells a temperature > 0 K")
    if T_max <= T_min:
        T_max = T_min * (1 + 1e-9) + 1e-9
    nodes = 1.0 / np.linspace(1.0 / T_min, 1.0 / T_max, n)
    nodes[0], nodes[-1] = T_min, T_max
    return nodes


def _line_species_of(key: str):
    """Catalogue species with lines for a Volume key ('Na' -> ['Na I'], 'Ba' -> ['Ba I', 'Ba II'], 'CO' -> ['CO']);
    band molecules and excited emitters are themselves ('CH' -> ['CH'], 'CH*' -> ['CH*']); None for a molecule
    with no bundled data ('SrCl2'); UnknownSpeciesError for an element with none."""
    if is_emitter(key) or is_band_species(key):
        return [key]
    names = {e.name: e for e in cat.list_species()}
    if key in names and names[key].kind == "molecule":
        return [key]
    stages = [format_spectrum(key, s) for s in (1, 2)] if is_element(key) else []
    found = [s for s in stages if s in names]
    if not found and not is_element(key):
        return None
    if not found:
        raise UnknownSpeciesError(f"volume species {key!r}: no bundled spectroscopic data (bundled elements and "
                                  f"molecules: {', '.join(sorted({e.element if e.kind == 'atom' else e.name for e in names.values()}))})")
    return [s for s in found if names[s].lines is not None]


def _scene_model(name: str, window, options: SpectralOptions):
    """(model, kind, None) of an absorber with lines in ``window``, or (None, None, why it is left out)."""
    lo, hi = options.wavelength_range
    rng = f"{lo * 1e9:.0f}-{hi * 1e9:.0f} nm"
    if is_emitter(name):
        if not options.chemiluminescence:
            return None, None, "chemiluminescence switched off (SpectralOptions.chemiluminescence = False)"
        return emitter(name), "chemiluminescence", None
    if is_band_species(name):
        model, kind = band_species(name), "band"
        lam = model.lines.wavelength
    elif cat.entry(name).kind == "molecule":
        model, kind = None, "molecule"     # built below, once its lines are known to reach the window
        lam = cat.load_lines(name).wavelength
    else:
        return bundled.species_model(name), cat.entry(name).kind, None
    if not np.any((lam >= window[0]) & (lam <= window[1])):
        return None, None, (f"no lines in {rng} (bundled lines {lam.min() * 1e9:.0f}-{lam.max() * 1e9:.0f} nm)")
    # a HITRAN molecule's model reads every isotopologue's TIPS table (~0.1 s each for H2O, CO2): only when needed
    return (bundled.species_model(name) if model is None else model), kind, None


def absorber_fields(temperature, number_density, soot_volume_fraction=None, *,
                    electron_density_background: float = DEFAULT_ELECTRON_DENSITY,
                    n_temperatures: int = 1024, stack_rows: int = 0) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """Weights of each absorber over the grid: number density of each ion stage [m^-3], f_v for soot.

    The element's total density is split between the neutral and singly ionised stage by the Saha equation with
    charge balance, n_e = n_ion + n_e,background (:func:`flamespec.spectra.populations.ionization_equilibrium`).
    Partition functions are interpolated from ``n_temperatures`` nodes (uniform in 1/T) to the grid's voxels;
    their relative interpolation error is < 1e-6 (they are nearly constant in flames).

    Molecules with HITRAN or band-system data ("CO", "CH", "SrOH" when bundled) and the excited emitters
    ("CH*", "C2*", "OH*", density of the excited state) pass through as their own weights; a molecule without
    bundled data is left out with a reason (an element without data is an error).

    Parameters
    ----------
    temperature : array_like
        Temperature field [K] (any shape; a scalar for a homogeneous slab).
    number_density : mapping str -> array_like
        Total number density of each element or molecule [m^-3] ("Na", "Ba", "CO", "CH*"), shaped like
        ``temperature``.
    soot_volume_fraction : array_like, optional
        Soot volume fraction f_v (dimensionless).
    electron_density_background : float
        Electrons from the flame's chemi-ionisation [m^-3].
    stack_rows : int
        > 0: the ion stages' fields are rows 0, 1, ... (in ``fields`` order) of one array with this many rows
        left after them, for a weight stack without copies (:func:`flamespec.render.assemble.build_medium`).

    Returns
    -------
    fields : name -> weight field (same shape as the volume's grid); only absorbers with lines (or soot)
    skipped : name -> why it was left out (zero density, no lines in the data, ...)
    """
    T = np.asarray(temperature, dtype=float)
    fields: dict[str, np.ndarray] = {}
    skipped: dict[str, str] = {}
    todo = []                   # the elements to split by the Saha balance: (n, species, neutral, ion or None)
    for key, n in number_density.items():
        n = np.broadcast_to(np.asarray(n, dtype=float), T.shape)
        if not np.any(n > 0):
            skipped[key] = "zero density everywhere"
            continue
        stages = _line_species_of(key)
        if stages is None:
            skipped[key] = "no bundled line list or band-system data for this molecule"
            continue
        if not stages:
            skipped[key] = "no bundled line list"
            continue
        if is_emitter(key) or is_band_species(key) or cat.entry(stages[0]).kind == "molecule":
            fields[key] = np.asarray(n, dtype=float)
            continue
        neutral, ion = format_spectrum(key, 1), format_spectrum(key, 2)
        sp = bundled.atomic_species(neutral) if neutral in stages else None
        if sp is None:
            skipped[key] = f"no line list of {neutral}"
            continue
        todo.append((n, sp, neutral, ion if ion in stages else None))
        fields.update({s: None for s in todo[-1][2:] if s is not None})      # placeholders keep the order
        if ion not in stages:
            skipped[ion] = "no bundled line list of the ion (its density is still in the Saha balance)"
    if todo:
        Tpos = T[T > 0] if T.ndim == 0 or float(T.min()) <= 0 else T     # T.min() of T > 0 is Tpos.min()
        Tn = temperature_nodes(max(float(Tpos.min()), 1.0) if Tpos.size else 1.0, float(T.max()), n_temperatures)
        rows = [s for _, _, *st in todo for s in st if s is not None]
        buf = np.empty((len(rows) + stack_rows,) + T.shape) if stack_rows > 0 else None
        out = {s: None if buf is None else buf[i] for i, s in enumerate(rows)}
        for n, sp, neutral, ion in todo:
            fields[neutral], i_f = saha_split(T, n, sp, Tn, 1.0 / Tn[::-1], electron_density_background,
                                               ion is not None, out[neutral], out.get(ion))
            if ion is not None:
                fields[ion] = i_f
    fv = None if soot_volume_fraction is None else np.asarray(soot_volume_fraction, dtype=float)
    if fv is not None and np.any(fv > 0):
        fields["soot"] = fv
    elif fv is not None:
        skipped["soot"] = "zero volume fraction everywhere"
    return fields, skipped


def scene_spectra(fields: dict[str, np.ndarray], T_min: float, T_max: float, pressure: float, path_length: float,
                  options: SpectralOptions = SpectralOptions()) -> SceneSpectra:
    """Tables of absorption and emission for the given absorbers.

    Parameters
    ----------
    fields : absorber name -> weight field (or a scalar weight); its maximum sets the column density used to
        decide which lines must be resolved (max weight * path_length)
    T_min, T_max : temperature range of the scene [K], T_min > 0
    pressure : gas pressure for line broadening [Pa]
    path_length : the longest path through the medium [m]
    options : :class:`SpectralOptions`

    Returns
    -------
    SceneSpectra
    """

    t_start = time.perf_counter()
    lo, hi = options.wavelength_range
    grid = SpectralGrid.uniform(lo, hi, options.bins)
    T = temperature_nodes(T_min, T_max, options.n_temperatures)
    T_lines = temperature_nodes(T_min, T_max, options.n_temperatures_lines)
    p = float(pressure)
    skipped: dict[str, str] = {}
    models = {}
    kinds: dict[str, str] = {}
    refined: dict[str, int] = {}
    for name, w in fields.items():
        if name == "soot":
            continue
        span = hi - lo
        window = (lo - 0.05 * span, hi + 0.05 * span)
        model, kind, why = _scene_model(name, window, options)
        if model is None:
            skipped[name] = why
            continue
        ld = model.line_data(T_lines, p, wavelength_range=window)
        if len(ld) == 0:
            skipped[name] = f"no lines in {lo * 1e9:.0f}-{hi * 1e9:.0f} nm"
            continue
        models[name] = model
        kinds[name] = kind
        refined[name] = 0
        if options.refine and kind != "chemiluminescence":     # kappa = 0: nothing optically thick to resolve
            column = float(np.max(w)) * float(path_length)
            tau_th = options.tau_threshold_bands if kind == "band" else options.tau_threshold
            ref = suggest_refinement(ld, column, tau_th)
            if np.any(ref.needs):
                sel = ref.needs
                grid = refine_around_lines(grid, ld.wavelength[sel], ref.width[sel], ref.half_extent[sel],
                                           options.refine_resolution)
                refined[name] = int(sel.sum())
    names, kap, reports = [], [], []
    direct: dict[int, np.ndarray] = {}        # row -> emission per excited molecule of a non-LTE emitter
    x_lines = 1.0 / T_lines
    x = 1.0 / T
    for name, model in models.items():
        t0 = time.perf_counter()
        # atoms and HITRAN molecules: no wing cutoff, every line's whole profile is deposited (a cutoff at N HWHM
        # loses ~2/(pi N) of a Lorentzian line); band systems (10^3-10^4 Doppler lines with only a natural Lorentz
        # width) are cut at BAND_WING_CUTOFF HWHM, which loses < (2/pi) (gamma_L / w_V) / N < 2e-5 of each line
        cut = BAND_WING_CUTOFF if kinds[name] in ("band", "chemiluminescence") else np.inf
        tab = species_table(grid, model, T_lines, p, profile=options.profile,
                            cull_epsilon=options.cull_epsilon, wing_cutoff=cut)
        xs = tab.cross_section                        # (nT_lines, nF), T_lines ascending in T
        # linear interpolation in 1/T onto the fine nodes (np.interp needs ascending abscissae)
        j = np.clip(np.searchsorted(-x_lines, -x, side="right") - 1, 0, x_lines.size - 2)
        f = (x - x_lines[j]) / (x_lines[j + 1] - x_lines[j])
        table = (1.0 - f)[:, None] * xs[j] + f[:, None] * xs[j + 1]
        names.append(name)
        kind = kinds[name]
        if kind == "chemiluminescence":
            direct[len(names) - 1] = np.maximum(table, 0.0)
            table = np.zeros_like(table)
        kap.append(np.maximum(table, 0.0))
        reports.append(AbsorberReport(name, kind, tab.n_lines_total, tab.n_lines_kept, tab.cull_bound,
                                      refined.get(name, 0), time.perf_counter() - t0))
    if "soot" in fields:
        t0 = time.perf_counter()
        lam = grid.centers
        ks = soot_absorption_coefficient(lam, 1.0, model=options.soot_model, extrapolate=True)
        names.append("soot")
        kap.append(np.broadcast_to(ks, (T.size, lam.size)).copy())
        reports.append(AbsorberReport("soot", "soot", seconds=time.perf_counter() - t0))
    nF = grid.n_bins
    kappa = np.stack(kap) if names else np.zeros((0, T.size, nF))
    emission = kirchhoff_emission(kappa, grid.edges, T)
    for row, table in direct.items():           # chemiluminescence: emission given, no Kirchhoff
        emission[row] = table
    return SceneSpectra(grid=grid, temperature=T, names=tuple(names), kappa=kappa, emission=emission,
                        cmf=cmf_bin_weights(grid.edges), skipped=skipped, report=tuple(reports),
                        seconds=time.perf_counter() - t_start)
