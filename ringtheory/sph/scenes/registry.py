"""The scene registry: each scene's builder, its command-line options and its names.

A :class:`SceneEntry` says what a scene is (its builder, a one-line summary), how
``ringtheory simulate`` offers it (its :class:`Option` flags, each a keyword of the
builder, whose default is the builder's own, so the paper's numbers come from
:mod:`ringtheory.paper_setup` through the builder's signature), its aliases, and at
which radius ``--orbits`` counts rotation periods.  A :class:`Registry` holds the
entries under their canonical names (the :attr:`~ringtheory.sph.Scene.name` a builder
gives its scene, so snapshots, sweep specs and checkpoint digests all use one spelling);
an alias is accepted everywhere a name is and read as the canonical name, never as a
second scene.  The toolkit's registry is :data:`ringtheory.sph.scenes.REGISTRY`; the
CLI (:mod:`ringtheory.sph.cli`) and the sweep (:mod:`ringtheory.sweep`) read their
choices and defaults from it.
"""
from __future__ import annotations

import inspect
from collections.abc import Mapping
from dataclasses import dataclass

__all__ = ["Option", "SceneEntry", "Registry", "PHYSICS_OPTIONS"]


@dataclass(frozen=True)
class Option:
    """A command-line option of a scene: ``--flag`` sets the builder keyword ``keyword``.

    Attributes
    ----------
    keyword : str
        The builder's keyword (``n_rings`` is given as ``--n-rings``).
    type : {int, float, str, bool}
        ``bool`` makes a switch (``--switch`` sets True).
    help : str
        What it is; the default shown beside it is read from the builder.
    choices : tuple, optional

    Examples
    --------
    >>> from ringtheory.sph.scenes import Option
    >>> Option("n_rings", int, "annulus rings").flag
    '--n-rings'
    """

    keyword: str
    type: type = float
    help: str = ""
    choices: tuple = None

    @property
    def flag(self):
        """``--`` and the keyword with ``-`` for ``_``."""
        return "--" + self.keyword.replace("_", "-")


#: the physics keywords that every scene of the paper takes (see :class:`~.Scene`)
PHYSICS_OPTIONS = (
    Option("h", float, "smoothing length (none: the scene's own, the spacing 2 pi a / n of a ring, "
                      "1.5 dr in the annulus)"),
    Option("alpha", float, "viscosity coefficient"),
    Option("eta2", float, "eta^2 of the viscous term (none: 0.01 h^2)"),
    Option("beta", float, "quadratic viscosity coefficient"),
    Option("switch", bool, "Monaghan's approaching-pairs switch"),
    Option("pressure", bool, "isothermal pressure P = c^2 rho"),
    Option("smoothing", str, "fixed h, or h_i from the number density (section 4's remedy)",
           choices=("fixed", "adaptive")),
    Option("gm", float, "G M of the central mass (the code units of the paper's numbers: 1); "
                        "orbits last 2 pi r^1.5 / sqrt(gm)"),
)


@dataclass(frozen=True)
class SceneEntry:
    """One scene of the registry.

    Attributes
    ----------
    name : str
        Canonical name: the ``Scene.name`` its builder gives, the name in sweep specs
        and snapshots.
    build : callable
        ``build(**keywords) -> Scene``; every keyword has a default.
    summary : str
        One line for ``ringtheory simulate --help``.
    options : tuple of Option
        The keywords the command line offers (each a keyword of ``build``).
    aliases : tuple of str
        Other spellings, read as ``name``.
    orbit_radius : str
        The ``Scene.params`` key of the radius at which ``--orbits`` counts rotation
        periods (default ``"radius"``; without that key, the innermost ring's radius).

    Examples
    --------
    >>> from ringtheory.sph.scenes import REGISTRY
    >>> entry = REGISTRY["double-ring"]                  # an alias reads as the name
    >>> entry.name, entry.default("separation"), entry.default("n")
    ('double_ring', 3.0, 200)
    """

    name: str
    build: object
    summary: str
    options: tuple = ()
    aliases: tuple = ()
    orbit_radius: str = "radius"

    def __post_init__(self):
        if not (isinstance(self.name, str) and self.name.isidentifier()):
            raise ValueError(f"a scene's name must be a Python identifier (it names the scene "
                             f"in specs and snapshots), got {self.name!r}")
        if not callable(self.build):
            raise ValueError(f"scene {self.name!r}: build must be callable, got {self.build!r}")
        params = self.parameters()
        for p in params.values():
            if p.default is inspect.Parameter.empty and p.kind not in (p.VAR_KEYWORD,
                                                                        p.VAR_POSITIONAL):
                raise ValueError(f"scene {self.name!r}: every keyword of its builder needs a "
                                 f"default (the registry's defaults are the builder's), "
                                 f"{p.name!r} has none")
        for opt in self.options:
            if opt.keyword not in params:
                raise ValueError(f"scene {self.name!r}: option {opt.flag} is not a keyword of "
                                 f"its builder {self.label}")
        object.__setattr__(self, "options", tuple(self.options))
        object.__setattr__(self, "aliases", tuple(self.aliases))

    @property
    def label(self):
        """The builder's dotted name (for messages)."""
        return f"{getattr(self.build, '__module__', '?')}.{getattr(self.build, '__qualname__', '?')}"

    def parameters(self):
        """The builder's keywords (``inspect.signature(build).parameters``)."""
        return inspect.signature(self.build).parameters

    def default(self, keyword):
        """The builder's default of ``keyword``."""
        return self.parameters()[keyword].default

    def __call__(self, **keywords):
        """Build the scene."""
        return self.build(**keywords)


class Registry(Mapping):
    """Scenes by canonical name; ``registry[alias]`` is the entry of the alias's name.

    Iterates over the canonical names in registration order.  :meth:`with_entry` makes
    a new registry with one more scene (the toolkit's own stays as it is).

    Examples
    --------
    >>> from ringtheory.sph.scenes import REGISTRY
    >>> list(REGISTRY), REGISTRY.aliases
    (['ring', 'double_ring', 'annulus'], {'double-ring': 'double_ring'})
    >>> REGISTRY.canonical("double-ring")
    'double_ring'
    >>> REGISTRY.canonical("rings")                    # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: scene must be one of ['ring', 'double_ring', 'annulus'] (alias: ...), got 'rings'
    """

    def __init__(self, entries=()):
        self._entries = {}
        self._aliases = {}
        self._flags = {}
        for entry in entries:
            self._add(entry)

    def _add(self, entry):
        if not isinstance(entry, SceneEntry):
            raise ValueError(f"a registry holds SceneEntry objects, got {type(entry).__name__}")
        for spelling in (entry.name, *entry.aliases):
            if spelling in self._entries or spelling in self._aliases:
                raise ValueError(f"scene name {spelling!r} is already registered")
        for opt in entry.options:
            seen = self._flags.get(opt.keyword)
            if seen is not None and (seen.type, seen.choices) != (opt.type, opt.choices):
                raise ValueError(f"scene {entry.name!r}: option {opt.flag} has type "
                                 f"{opt.type.__name__} and choices {opt.choices}, another scene "
                                 f"gives it {seen.type.__name__} and {seen.choices}; one flag, "
                                 f"one meaning")
            self._flags.setdefault(opt.keyword, opt)
        self._entries[entry.name] = entry
        for alias in entry.aliases:
            self._aliases[alias] = entry.name

    def with_entry(self, entry):
        """A new registry: these scenes and ``entry``."""
        return Registry([*self._entries.values(), entry])

    @property
    def aliases(self):
        """``{alias: canonical name}``."""
        return dict(self._aliases)

    @property
    def names(self):
        """The canonical names, in order."""
        return tuple(self._entries)

    def options(self):
        """Every scene's options, each keyword once: ``{keyword: Option}`` (first help wins)."""
        return dict(self._flags)

    def canonical(self, name):
        """The canonical name of ``name`` (a name or an alias); ValueError otherwise."""
        if isinstance(name, str):
            if name in self._entries:
                return name
            if name in self._aliases:
                return self._aliases[name]
        aliases = ", ".join(f"{a} = {n}" for a, n in self._aliases.items())
        raise ValueError(f"scene must be one of {list(self._entries)}"
                         + (f" (alias: {aliases})" if aliases else "") + f", got {name!r}")

    def __getitem__(self, name):
        try:
            return self._entries[self.canonical(name)]
        except ValueError as exc:
            raise KeyError(str(exc)) from None

    def __iter__(self):
        return iter(self._entries)

    def __len__(self):
        return len(self._entries)

    def __repr__(self):
        return f"Registry({list(self._entries)})"
