"""The web layer's business rules, between the routers (:mod:`starcal.api.routes`) and storage
(:mod:`starcal.db`): sessions and their status machine, reductions and their context, the
review bundle and decision, history statistics, exports. Services never import the api."""
