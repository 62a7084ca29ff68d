"""clinic_app.services"""
