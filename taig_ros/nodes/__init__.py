"""The TAIG nodes (executor, interactive manager, primitive server) and the parts they share."""
