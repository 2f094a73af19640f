"""What carries TAIG messages between nodes: endpoints, the remote library client, library descriptions."""
