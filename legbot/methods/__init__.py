"""Methods: each paper's decision layer, registered by name in legbot.methods.base.CONTROLLERS.

Importing this package imports every method module, so that all of them are registered.
"""

from legbot.methods import walk  # noqa: F401  (registers "walk")
from legbot.methods import tactile  # noqa: F401  (registers "tactile")
from legbot.methods import titan8  # noqa: F401  (registers "titan8")
from legbot.methods import cpg  # noqa: F401  (registers "cpg")
from legbot.methods import centauro  # noqa: F401  (registers "centauro")
from legbot.methods import hyq  # noqa: F401  (registers "hyq")
