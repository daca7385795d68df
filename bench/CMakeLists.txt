gazed_add_subfolders()
